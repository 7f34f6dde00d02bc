// LinkMonitor: rate over the last second, loss from sequence gaps (with wrap-around and duplicates), RTT from
// TIMESYNC, link timeout, synchronisation error.
#include <gtest/gtest.h>

#include "vdt/d2p/link_monitor.hpp"

namespace d2p = vdt::d2p;
using namespace std::chrono_literals;

namespace {
const d2p::SteadyClock::time_point t0{std::chrono::seconds(50)};
}

TEST(D2pLinkMonitor, SetpointRateOverTheLastSecond) {
  d2p::LinkMonitor m;
  const auto period = std::chrono::nanoseconds(33'333'334);  // a hair over 1/30 s: 30 fit in a second
  auto t = t0;
  for (int i = 0; i < 90; ++i, t += period) m.setpoint_sent(t);
  EXPECT_EQ(m.setpoint_rate_hz(t - period), 30.0);
  for (int i = 0; i < 20; ++i, t += 2 * period) m.setpoint_sent(t);  // drop to 15 Hz
  EXPECT_EQ(m.setpoint_rate_hz(t - 2 * period), 15.0);
  EXPECT_EQ(m.setpoint_rate_hz(t + 5s), 0.0);
}

TEST(D2pLinkMonitor, LossFromSequenceGaps) {
  d2p::LinkMonitor m;
  for (int s = 0; s < 10; ++s) m.telemetry_frame(1, 1, static_cast<std::uint8_t>(s), t0);
  EXPECT_EQ(m.telemetry_loss_ratio(), 0.0);
  m.telemetry_frame(1, 1, 13, t0);  // 10, 11, 12 lost
  EXPECT_EQ(m.telemetry_lost(), 3u);
  EXPECT_DOUBLE_EQ(m.telemetry_loss_ratio(), 3.0 / 14.0);
  // Wrap-around is no loss; a duplicate is no loss either.
  for (int s : {254, 255, 0, 1}) m.telemetry_frame(1, 2, static_cast<std::uint8_t>(s), t0);
  m.telemetry_frame(1, 2, 1, t0);
  EXPECT_EQ(m.telemetry_lost(), 3u);
  // Another component's stream has its own counter.
  m.telemetry_frame(1, 2, 3, t0);
  EXPECT_EQ(m.telemetry_lost(), 4u);
}

// A radio that reorders (the scenario's jittered relay does) must not look lossy: a late frame fills its hole.
TEST(D2pLinkMonitor, ReorderedFramesAreNotLost) {
  d2p::LinkMonitor m;
  for (int s : {1, 2, 4, 3, 5, 7, 6, 8}) m.telemetry_frame(1, 1, static_cast<std::uint8_t>(s), t0);
  EXPECT_EQ(m.telemetry_lost(), 0u);
  EXPECT_EQ(m.telemetry_received(), 8u);
  m.telemetry_frame(1, 1, 6, t0);  // a duplicate of a late one
  EXPECT_EQ(m.telemetry_received(), 8u);
  EXPECT_EQ(m.telemetry_lost(), 0u);
  m.telemetry_frame(1, 1, 11, t0);  // 9 and 10 are missing; 10 comes late, 9 never
  m.telemetry_frame(1, 1, 10, t0);
  m.telemetry_frame(1, 1, 12, t0);
  EXPECT_EQ(m.telemetry_lost(), 1u);
  EXPECT_DOUBLE_EQ(m.telemetry_loss_ratio(), 1.0 / 12.0);
  // Across the wrap: 255 arrives after 0.
  for (int s : {253, 254, 0, 255, 1}) m.telemetry_frame(2, 1, static_cast<std::uint8_t>(s), t0);
  EXPECT_EQ(m.telemetry_lost(), 1u);
}

TEST(D2pLinkMonitor, RoundTripTimeFromTimesync) {
  d2p::LinkMonitor m;
  EXPECT_FALSE(m.round_trip_time_s());
  const std::int64_t a = m.timesync_request(t0);
  const std::int64_t b = m.timesync_request(t0 + 1s);
  EXPECT_FALSE(m.timesync_answer(12345, t0 + 1s + 3ms)) << "not one of ours";
  EXPECT_TRUE(m.timesync_answer(b, t0 + 1s + 25ms));
  EXPECT_NEAR(*m.round_trip_time_s(), 0.025, 1e-12);
  EXPECT_FALSE(m.timesync_answer(a, t0 + 2s)) << "older requests are given up once a newer one is answered";
  EXPECT_NEAR(*m.round_trip_time_s(), 0.025, 1e-12);
}

TEST(D2pLinkMonitor, LinkUpUntilTheTelemetryTimeout) {
  d2p::LinkMonitor m(1500ms);
  EXPECT_FALSE(m.link_up(t0));
  m.telemetry_frame(1, 1, 0, t0);
  EXPECT_TRUE(m.link_up(t0 + 1500ms));
  EXPECT_FALSE(m.link_up(t0 + 1501ms));
  EXPECT_THROW(d2p::LinkMonitor(0ms), d2p::D2pError);
}

TEST(D2pLinkMonitor, SynchronisationError) {
  d2p::LinkMonitor m;
  m.sync({3, 4, 0}, {1, 0, 0}, {0, 0, 0}, {0, 0, 0});
  EXPECT_DOUBLE_EQ(m.sync_position_error_m(), 5.0);
  EXPECT_DOUBLE_EQ(m.sync_velocity_error_mps(), 1.0);
}
