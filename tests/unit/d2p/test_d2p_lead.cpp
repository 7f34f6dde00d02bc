// The setpoint lead: the prediction of the twin's state, the online estimate of the aircraft's response lag
// (recovered from a simulated first-order aircraft with a transport delay, refused without excitation,
// bounded), and the bridge sending led setpoints only while the aircraft is flown, still inside the firmware
// limits.
#include <gtest/gtest.h>

#include <cmath>

#include "fake_aircraft.hpp"
#include "vdt/d2p/lead_compensator.hpp"

namespace d2p = vdt::d2p;
using d2p::LeadCompensator;
using d2p::LeadConfig;
using d2p::LeadMode;

namespace {

constexpr std::int64_t kMs = 1'000'000;

d2p::TwinSample twin_at(std::int64_t t_ns, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  d2p::TwinSample s;
  s.stamp_ns = t_ns;
  s.position_ned_m = p;
  s.velocity_ned_mps = v;
  return s;
}

// A square-ish velocity schedule: 3 m/s north, east, south, west, 4 s each, smooth 1 s ramps.
Eigen::Vector3d schedule(double t) {
  const Eigen::Vector3d legs[] = {{3, 0, 0}, {0, 3, 0}, {-3, 0, 0}, {0, -3, 0}};
  const int k = static_cast<int>(std::floor(t / 4.0));
  const double in_leg = t - 4.0 * k;
  const Eigen::Vector3d now = legs[k % 4];
  const Eigen::Vector3d before = legs[(k + 3) % 4];
  const double f = std::min(in_leg / 1.0, 1.0);
  return before + f * (now - before);
}

// Feeds the compensator the setpoints of `schedule` at 30 Hz and an aircraft that follows them with a pure
// delay plus a first-order lag, its telemetry at 50 Hz; returns the compensator after `seconds`.
LeadCompensator fly(LeadConfig cfg, double delay_s, double time_constant_s, double seconds, double round_trip_s = -1) {
  LeadCompensator lead(cfg);
  Eigen::Vector3d v_aircraft = schedule(0.0);
  const double dt = 0.001;
  for (int i = 0; i * dt < seconds; ++i) {
    const double t = i * dt;
    const auto t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
    const Eigen::Vector3d target = t >= delay_s ? schedule(t - delay_s) : schedule(0.0);
    v_aircraft += (target - v_aircraft) * (dt / time_constant_s);
    if (i % 33 == 0) lead.observe_setpoint(t_ns, schedule(t));
    if (i % 20 == 0) lead.observe_aircraft(t_ns, v_aircraft);
    if (i % 100 == 0) lead.update(t_ns, round_trip_s);
  }
  return lead;
}

}  // namespace

TEST(Lead, PredictsTheTwinAheadWithItsOwnAcceleration) {
  LeadConfig cfg;
  cfg.mode = LeadMode::fixed;
  cfg.lead_s = 0.4;
  LeadCompensator lead(cfg);
  // Constant acceleration 2 m/s^2 north from rest at p = 0: the prediction is exact.
  d2p::TwinSample last;
  for (int i = 0; i <= 20; ++i) {
    const double t = i * 0.01;
    last = twin_at(i * 10 * kMs, {t * t, 0, -5}, {2 * t, 0, 0});
    lead.observe_twin(last);
  }
  const d2p::TwinSample led = lead.lead(last);
  const double t = 0.2 + 0.4;
  EXPECT_NEAR(led.position_ned_m.x(), t * t, 1e-9);
  EXPECT_NEAR(led.velocity_ned_mps.x(), 2 * t, 1e-9);
  EXPECT_EQ(led.position_ned_m.z(), -5.0);
  EXPECT_EQ(led.stamp_ns, last.stamp_ns);  // the setpoint still names the state it was made from
}

TEST(Lead, NeverLeadsATwinOnTheGroundOrWhenOff) {
  LeadConfig cfg;
  cfg.mode = LeadMode::fixed;
  LeadCompensator lead(cfg);
  d2p::TwinSample ground = twin_at(0, {1, 2, 0}, {0, 0, 1});
  ground.on_ground = true;
  EXPECT_EQ(lead.lead(ground).position_ned_m, ground.position_ned_m);
  LeadCompensator off{LeadConfig{}};
  const auto moving = twin_at(0, {1, 2, -3}, {3, 0, 0});
  EXPECT_EQ(off.lead(moving).position_ned_m, moving.position_ned_m);
  EXPECT_EQ(off.lead_s(), 0.0);
}

TEST(Lead, ClampsTheTwinAcceleration) {
  LeadConfig cfg;
  cfg.mode = LeadMode::fixed;
  cfg.lead_s = 0.5;
  cfg.max_acceleration_mps2 = 1.0;
  LeadCompensator lead(cfg);
  lead.observe_twin(twin_at(0, {0, 0, 0}, {0, 0, 0}));
  const auto jump = twin_at(100 * kMs, {0, 0, 0}, {10, 0, 0});  // 100 m/s^2: a glitch, not a manoeuvre
  lead.observe_twin(jump);
  EXPECT_NEAR(lead.lead(jump).velocity_ned_mps.x(), 10 + 1.0 * 0.5, 1e-9);
}

TEST(Lead, EstimatesTheAircraftResponseLag) {
  LeadConfig cfg;
  cfg.mode = LeadMode::adaptive;
  cfg.lead_s = 0.0;
  // A 0.15 s transport delay plus a 0.2 s first-order lag: a velocity lag of about 0.35 s.
  const LeadCompensator lead = fly(cfg, 0.15, 0.2, 20.0);
  ASSERT_TRUE(lead.response_lag_s());
  EXPECT_NEAR(*lead.response_lag_s(), 0.35, 0.05);
  EXPECT_NEAR(lead.lead_s(), *lead.response_lag_s(), 1e-9);
  EXPECT_GE(lead.estimates(), 10U);
}

TEST(Lead, TakesTheDownlinkShareOfTheRoundTripOff) {
  LeadConfig cfg;
  cfg.mode = LeadMode::adaptive;
  const LeadCompensator lead = fly(cfg, 0.15, 0.2, 20.0, 0.1);
  ASSERT_TRUE(lead.response_lag_s());
  EXPECT_NEAR(lead.lead_s(), *lead.response_lag_s() - 0.05, 1e-9);
}

TEST(Lead, IsBoundedByMaxLead) {
  LeadConfig cfg;
  cfg.mode = LeadMode::adaptive;
  cfg.lead_s = 0.1;
  cfg.max_lead_s = 0.2;
  const LeadCompensator lead = fly(cfg, 0.3, 0.2, 20.0);
  ASSERT_TRUE(lead.response_lag_s());
  EXPECT_GT(*lead.response_lag_s(), 0.35);  // seen as long ...
  EXPECT_DOUBLE_EQ(lead.lead_s(), 0.2);     // ... but led no further than allowed
}

TEST(Lead, KeepsItsLeadWithoutExcitation) {
  LeadConfig cfg;
  cfg.mode = LeadMode::adaptive;
  cfg.lead_s = 0.25;
  LeadCompensator lead(cfg);
  // A steady 3 m/s north: no change to line up, so no estimate.
  for (int i = 0; i < 600; ++i) {
    const std::int64_t t = i * 33 * kMs;
    lead.observe_setpoint(t, {3, 0, 0});
    lead.observe_aircraft(t + 5 * kMs, {3, 0, 0});
    lead.update(t, -1);
  }
  EXPECT_FALSE(lead.response_lag_s());
  EXPECT_DOUBLE_EQ(lead.lead_s(), 0.25);
}

TEST(Lead, RefusesBadConfiguration) {
  const auto bad = [](auto edit) {
    LeadConfig c;
    edit(c);
    EXPECT_THROW(c.validate(), d2p::D2pError);
  };
  bad([](LeadConfig& c) { c.max_lead_s = 0.0; });
  bad([](LeadConfig& c) { c.lead_s = 0.7; });  // above max_lead_s 0.6
  bad([](LeadConfig& c) { c.lead_s = std::nan(""); });
  bad([](LeadConfig& c) { c.window_s = 0.5; });
  bad([](LeadConfig& c) { c.min_excitation_mps = 0.0; });
  bad([](LeadConfig& c) { c.max_acceleration_mps2 = -1.0; });
  bad([](LeadConfig& c) { c.mode = static_cast<LeadMode>(7); });
  try {
    LeadConfig c;
    c.lead_s = 0.7;
    c.validate();
  } catch (const d2p::D2pError& e) {
    EXPECT_NE(std::string(e.what()).find("lead.lead_s"), std::string::npos) << e.what();
  }
}
