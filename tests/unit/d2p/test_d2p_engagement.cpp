// The bridge against a scripted PX4 on a fake clock: the engagement order (stream >= 1 s, Offboard, arm,
// engaged), retries, rejections, the re-anchor, the safety stop on a stale, unhealthy or invalid twin (Hold,
// and no setpoint made from a stale state), explicit re-engagement, disengage to Land, the GCS heartbeat and
// the telemetry that becomes the aircraft's state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fake_aircraft.hpp"

namespace d2p = vdt::d2p;
namespace mav = vdt::mavlink;
using d2p::EngagementState;
using d2p::testing::FakeAircraft;
using d2p::testing::RecordingOutput;
using namespace std::chrono_literals;

namespace {

constexpr auto kPeriod = std::chrono::nanoseconds(33'333'333);

struct Rig {
  explicit Rig(d2p::BridgeConfig c = {}) : cfg(std::move(c)) {
    out.now = now;
    slot = now;
    bridge.emplace(cfg, now);
    twin.position_ned_m = {0, 0, 0};
    twin.velocity_ned_mps = {0, 0, 0};
  }

  // One stream period as the gateway runs it: the twin state arrives when its slot is due, then aircraft
  // telemetry, then the bridge's tick at its phase (twin_arrival ticks `grace` after the slot), then the
  // aircraft's answers.
  void step() {
    slot = slot + kPeriod;
    while (slot.steady < now.steady) slot = slot + kPeriod;  // a test moved the clock on by hand
    set_now(slot);
    if (twin_live) {
      twin.stamp_ns = now.wall_ns + twin_clock_offset_ns;
      ++twin.sequence;
      bridge->on_twin_state(twin, now, out);
    }
    if (aircraft_live) {
      ac.heartbeat();
      ac.local_position();
    }
    if (link_up) ac.deliver(*bridge, out);
    set_now(slot + bridge->tick_phase());
    bridge->tick(now, out);
    exchange();
  }
  void set_now(const d2p::Instant& t) {
    now = t;
    out.now = t;
  }
  void exchange() {
    for (int i = 0; i < 3; ++i) {
      if (!link_up) {
        cursor = out.frames.size();  // lost on the way up
        ac.outbox.clear();           // and on the way down
        return;
      }
      ac.take(out.frames, cursor);
      ac.deliver(*bridge, out);
    }
  }
  void run(std::chrono::nanoseconds d) {
    const auto end = now.steady + d;
    while (now.steady < end) step();
  }
  bool run_until(EngagementState s, std::chrono::nanoseconds limit = 10s) {
    const auto end = now.steady + limit;
    while (bridge->engagement() != s && now.steady < end) step();
    return bridge->engagement() == s;
  }
  void healthy() { bridge->on_twin_health(true, "", now, out); }
  void engage() {
    bridge->on_request(d2p::EngagementRequest::engage, now, out);
    exchange();
  }
  // A healthy twin, ENGAGE, and the whole PX4 order through to ENGAGED.
  bool engage_fully() {
    healthy();
    run(100ms);
    engage();
    return run_until(EngagementState::engaged);
  }

  d2p::BridgeConfig cfg;
  d2p::Instant now{d2p::SteadyClock::time_point(std::chrono::seconds(1000)), 1'700'000'000'000'000'000};
  d2p::Instant slot;  // the due time of the current stream slot
  std::optional<d2p::Bridge> bridge;
  RecordingOutput out;
  FakeAircraft ac;
  std::size_t cursor = 0;
  d2p::TwinSample twin;
  bool twin_live = true;
  std::int64_t twin_clock_offset_ns = 0;  // the twin host's clock against ours
  bool aircraft_live = true;
  bool link_up = true;  // false: every frame in either direction is lost
};

// Index in the aircraft's log of the first COMMAND_LONG with that command (or of a mode), -1 if none.
long first_command(const FakeAircraft& ac, mav::MavCmd cmd, std::optional<mav::Px4Mode> mode = std::nullopt) {
  for (std::size_t i = 0; i < ac.log.size(); ++i) {
    auto c = mav::decode<mav::CommandLong>(ac.log[i].frame);
    if (c && c->command == cmd && (!mode || mav::px4_mode_from_command(*c) == mode)) return static_cast<long>(i);
  }
  return -1;
}

std::size_t setpoints_before(const FakeAircraft& ac, long index) {
  std::size_t n = 0;
  for (long i = 0; i < index; ++i) n += mav::decode<mav::SetPositionTargetLocalNed>(ac.log[static_cast<std::size_t>(i)].frame).has_value();
  return n;
}

// Every engagement test runs with both setpoint triggers: the safety rules must not depend on the trigger.
class D2pEngagement : public ::testing::TestWithParam<d2p::SetpointTrigger> {
 protected:
  [[nodiscard]] d2p::BridgeConfig config() const {
    d2p::BridgeConfig c;
    c.setpoint_trigger = GetParam();
    return c;
  }
};

}  // namespace

TEST_P(D2pEngagement, FollowsPx4OrderStreamOffboardArm) {
  Rig rig(config());
  rig.healthy();
  rig.run(200ms);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::disengaged);
  EXPECT_TRUE(rig.ac.received<mav::SetPositionTargetLocalNed>().empty()) << "nothing streams before ENGAGE";
  rig.engage();
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::streaming);
  const auto engaged_at = rig.now;
  ASSERT_TRUE(rig.run_until(EngagementState::engaged)) << d2p::to_string(rig.bridge->engagement());

  const long mode = first_command(rig.ac, mav::MavCmd::do_set_mode, mav::px4_mode::offboard);
  const long arm = first_command(rig.ac, mav::MavCmd::component_arm_disarm);
  ASSERT_GE(mode, 0);
  ASSERT_GT(arm, mode) << "arming comes after the Offboard switch";
  EXPECT_GE(setpoints_before(rig.ac, mode), 30u) << "at least 1 s at 30 Hz streamed before DO_SET_MODE";
  EXPECT_GE(rig.ac.log[static_cast<std::size_t>(mode)].at.steady - engaged_at.steady, 1s);
  const auto arm_cmd = mav::decode<mav::CommandLong>(rig.ac.log[static_cast<std::size_t>(arm)].frame);
  EXPECT_EQ(arm_cmd->param1, 1.0F);
  EXPECT_EQ(arm_cmd->target_system, 1);
  EXPECT_EQ(arm_cmd->target_component, 1);
  EXPECT_TRUE(rig.ac.armed);

  // The state order as events saw it.
  std::vector<std::string> codes;
  for (const auto& e : rig.out.events)
    if (e.code.rfind("engagement.", 0) == 0) codes.push_back(e.code);
  EXPECT_EQ(codes, (std::vector<std::string>{"engagement.streaming", "engagement.switching_offboard",
                                             "engagement.arming", "engagement.engaged"}));

  // Re-anchor: the twin is asked to jump to the aircraft, and the setpoints start at the aircraft.
  ASSERT_EQ(rig.out.reanchors.size(), 1u);
  EXPECT_EQ(rig.out.reanchors[0].position_ned_m, Eigen::Vector3d(5, -2, 0));
  const auto sps = rig.ac.received<mav::SetPositionTargetLocalNed>();
  ASSERT_FALSE(sps.empty());
  EXPECT_FLOAT_EQ(sps.front().first.x, 5.0F);
  EXPECT_FLOAT_EQ(sps.front().first.y, -2.0F);
  EXPECT_EQ(sps.front().first.type_mask, 0x09C0);
  EXPECT_EQ(sps.front().first.coordinate_frame, mav::MavFrame::local_ned);

  // Engaged: the twin climbs, the setpoint follows with the offset frozen, within the envelope.
  rig.twin.velocity_ned_mps = {10, 0, -1};
  rig.twin.position_ned_m = {0, 0, -1};
  rig.step();
  const auto last = rig.ac.received<mav::SetPositionTargetLocalNed>().back().first;
  EXPECT_FLOAT_EQ(last.z, -1.0F);
  EXPECT_FLOAT_EQ(last.x, 5.0F);
  EXPECT_EQ(last.vx, 3.0F) << "10 m/s clamped to the firmware's 3 m/s";
  EXPECT_EQ(last.vz, -1.0F);
  EXPECT_EQ(rig.out.setpoints.size(), rig.ac.received<mav::SetPositionTargetLocalNed>().size())
      << "each datagram is reported as sent";
}

TEST_P(D2pEngagement, UnansweredModeCommandsAreRetriedWithTheConfirmationCounter) {
  Rig rig(config());
  rig.ac.drop_mode_commands = 2;
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  std::vector<int> confirmations;
  std::vector<d2p::SteadyClock::time_point> at;
  for (const auto& [c, t] : rig.ac.received<mav::CommandLong>()) {
    if (c.command == mav::MavCmd::do_set_mode) {
      confirmations.push_back(c.confirmation);
      at.push_back(t.steady);
    }
  }
  EXPECT_EQ(confirmations, (std::vector<int>{0, 1, 2}));
  ASSERT_EQ(at.size(), 3u);
  EXPECT_NEAR(std::chrono::duration<double>(at[1] - at[0]).count(), 0.5, kPeriod.count() * 1e-9);
}

TEST_P(D2pEngagement, ARejectedOffboardSwitchStopsTheEngagement) {
  Rig rig(config());
  rig.ac.mode_result = mav::MavResult::temporarily_rejected;
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::disengaged, 3s));
  EXPECT_TRUE(rig.out.has_event("engage.failed"));
  EXPECT_EQ(first_command(rig.ac, mav::MavCmd::component_arm_disarm), -1) << "never arm outside Offboard";
  const std::size_t n = rig.ac.received<mav::SetPositionTargetLocalNed>().size();
  rig.run(1s);
  EXPECT_EQ(rig.ac.received<mav::SetPositionTargetLocalNed>().size(), n) << "the stream stops";
}

TEST_P(D2pEngagement, OffboardAcceptedButNeverShownFails) {
  Rig rig(config());
  rig.ac.apply_mode = false;
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::switching_offboard));
  ASSERT_TRUE(rig.run_until(EngagementState::disengaged, 5s));
  EXPECT_TRUE(rig.out.has_event("engage.failed"));
}

TEST_P(D2pEngagement, StaleTwinStopsTheStreamAndCommandsHold) {
  Rig rig(config());
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  const std::int64_t last_twin = rig.twin.stamp_ns;
  rig.twin_live = false;  // the twin stops publishing mid-flight
  ASSERT_TRUE(rig.run_until(EngagementState::holding, 2s));
  const auto held_at = rig.now;
  EXPECT_LE(held_at.wall_ns - last_twin, (300ms + kPeriod).count()) << "detected at the first tick past the threshold";

  // Every setpoint was made from a twin state younger than the threshold when it left.
  for (const auto& s : rig.out.setpoints) {
    EXPECT_LE(s.at.wall_ns - s.sp.twin_stamp_ns, std::chrono::nanoseconds(300ms).count()) << "setpoint " << s.sequence;
  }
  const long hold = first_command(rig.ac, mav::MavCmd::do_set_mode, mav::px4_mode::auto_loiter);
  ASSERT_GE(hold, 0) << "Hold (AUTO.LOITER) commanded";
  EXPECT_EQ(rig.ac.custom_mode, mav::encode_px4_custom_mode(mav::px4_mode::auto_loiter));
  EXPECT_TRUE(rig.out.has_event("safety.stop"));
  const std::size_t n = rig.ac.received<mav::SetPositionTargetLocalNed>().size();
  EXPECT_EQ(setpoints_before(rig.ac, hold), n) << "no setpoint after the Hold";

  // A fresh twin alone does not resume: only an explicit ENGAGE does, in PX4's order again.
  rig.twin_live = true;
  rig.run(1s);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::holding);
  EXPECT_EQ(rig.ac.received<mav::SetPositionTargetLocalNed>().size(), n);
  EXPECT_GT(rig.bridge->report(rig.now).setpoints_withheld, 0u);
  rig.engage();
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::streaming);
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  EXPECT_EQ(rig.out.reanchors.size(), 2u) << "re-anchored again at the new engagement";
}

TEST_P(D2pEngagement, LostLinkStopsTheStreamAndOnlyAnEngageResumesAfterItIsBack) {
  Rig rig(config());
  ASSERT_TRUE(rig.engage_fully());
  const std::size_t sent_before = rig.out.setpoints.size();
  const auto lost_at = rig.now.steady;
  rig.link_up = false;
  ASSERT_TRUE(rig.run_until(EngagementState::holding, 3s));
  const auto detected = rig.now.steady - lost_at;
  EXPECT_GE(detected, rig.cfg.telemetry_timeout) << "not before the telemetry timeout";
  EXPECT_LE(detected, rig.cfg.telemetry_timeout + 2 * kPeriod);
  EXPECT_TRUE(rig.out.has_event("link.lost"));
  EXPECT_TRUE(rig.out.has_event("safety.stop"));
  const std::size_t sent_at_stop = rig.out.setpoints.size();
  // Nothing is streamed into the dead link after the stop; the Hold is retried and then reported as failed.
  rig.run(4s);
  EXPECT_EQ(rig.out.setpoints.size(), sent_at_stop);
  EXPECT_GT(sent_at_stop, sent_before);
  EXPECT_TRUE(rig.out.has_event("safety.hold_failed"));

  // Back: the link is reported restored, the aircraft (which held on its own) is not driven again until ENGAGE.
  rig.ac.custom_mode = mav::encode_px4_custom_mode(mav::px4_mode::auto_loiter);  // PX4's COM_OBL_RC_ACT
  rig.link_up = true;
  rig.run(1s);
  EXPECT_TRUE(rig.out.has_event("link.restored"));
  EXPECT_TRUE(rig.bridge->report(rig.now).link_up);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::holding);
  EXPECT_EQ(rig.out.setpoints.size(), sent_at_stop);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  EXPECT_EQ(rig.out.reanchors.size(), 2u) << "re-anchored to where the aircraft held";
}

TEST_P(D2pEngagement, ATwinThatTouchesDownHandsTheAircraftToLand) {
  Rig rig(config());
  rig.twin.on_ground = true;  // engaged on the ground, before the take-off
  ASSERT_TRUE(rig.engage_fully());
  rig.run(1s);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::engaged) << "a twin still on the ground is no touchdown";
  rig.twin.on_ground = false;  // takes off, flies
  rig.run(2s);
  EXPECT_EQ(first_command(rig.ac, mav::MavCmd::do_set_mode, mav::px4_mode::auto_land), -1);
  rig.twin.on_ground = true;  // touches down
  ASSERT_TRUE(rig.run_until(EngagementState::disengaged, 2s));
  const long land = first_command(rig.ac, mav::MavCmd::do_set_mode, mav::px4_mode::auto_land);
  ASSERT_GE(land, 0) << "AUTO.LAND commanded";
  EXPECT_EQ(setpoints_before(rig.ac, land), rig.ac.received<mav::SetPositionTargetLocalNed>().size())
      << "the stream stops at the hand-off";
  EXPECT_TRUE(rig.out.has_event("engagement.disengaging"));

  d2p::BridgeConfig off = config();
  off.land_with_twin = false;
  Rig keep(off);
  ASSERT_TRUE(keep.engage_fully());
  keep.twin.on_ground = false;
  keep.run(1s);
  keep.twin.on_ground = true;
  keep.run(1s);
  EXPECT_EQ(keep.bridge->engagement(), EngagementState::engaged) << "land_with_twin: false keeps following";
}

TEST_P(D2pEngagement, StaleTwinIsRefusedEvenBetweenTicksWithAFakeClockJump) {
  Rig rig(config());
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  const std::size_t n = rig.out.setpoints.size();
  // The clock jumps past the threshold without a new twin state: the very next tick must not send.
  rig.now = rig.now + 301ms;
  rig.out.now = rig.now;
  rig.bridge->tick(rig.now, rig.out);
  EXPECT_EQ(rig.out.setpoints.size(), n);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::holding);
}

TEST_P(D2pEngagement, UnhealthyTwinCommandsHoldAtOnce) {
  Rig rig(config());
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  const std::size_t frames = rig.out.frames.size();
  rig.bridge->on_twin_health(false, "flight-dynamics writer lost", rig.now, rig.out);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::holding);
  ASSERT_GT(rig.out.frames.size(), frames) << "the Hold command leaves in the same call";
  const auto c = mav::decode<mav::CommandLong>(rig.out.frames[frames].frame);
  ASSERT_TRUE(c);
  EXPECT_EQ(mav::px4_mode_from_command(*c), mav::px4_mode::auto_loiter);
  EXPECT_EQ(c->param1, 1.0F + 128.0F) << "the armed flag rides along";
  const std::size_t n = rig.out.setpoints.size();
  rig.run(500ms);
  EXPECT_EQ(rig.out.setpoints.size(), n);
}

TEST_P(D2pEngagement, EngageIsRefusedWhileTheTwinIsUnhealthyOrTheAircraftSilent) {
  Rig rig(config());
  rig.run(100ms);
  rig.engage();
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::disengaged);
  EXPECT_TRUE(rig.out.has_event("engage.rejected"));

  Rig silent;
  silent.aircraft_live = false;
  silent.healthy();
  silent.run(100ms);
  silent.engage();
  EXPECT_EQ(silent.bridge->engagement(), EngagementState::disengaged);
}

TEST_P(D2pEngagement, NonFiniteTwinIsASafetyStop) {
  Rig rig(config());
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  const std::size_t n = rig.out.setpoints.size();
  rig.twin.velocity_ned_mps.x() = std::numeric_limits<double>::quiet_NaN();
  rig.step();
  EXPECT_EQ(rig.out.setpoints.size(), n) << "no setpoint from a NaN state";
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::holding);
}

TEST_P(D2pEngagement, AutoEngageOnceAndDisengageToLand) {
  d2p::BridgeConfig cfg = config();
  cfg.auto_engage = true;
  cfg.type_mask = d2p::masks::velocity_yaw;
  Rig rig(cfg);
  rig.healthy();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  EXPECT_EQ(rig.ac.received<mav::SetPositionTargetLocalNed>().back().first.type_mask, 0x09C7);
  rig.bridge->on_request(d2p::EngagementRequest::disengage_land, rig.now, rig.out);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::disengaging);
  rig.exchange();
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::disengaged);
  EXPECT_EQ(rig.ac.custom_mode, mav::encode_px4_custom_mode(mav::px4_mode::auto_land));
  rig.run(3s);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::disengaged) << "auto-engage happens only once";
}

TEST_P(D2pEngagement, GcsHeartbeatAndTimesyncAtOneHertz) {
  Rig rig(config());
  rig.run(3s);
  const auto hbs = rig.ac.received<mav::Heartbeat>();
  ASSERT_GE(hbs.size(), 3u);
  ASSERT_LE(hbs.size(), 4u);
  EXPECT_EQ(hbs[0].first.type, mav::MavType::gcs);
  EXPECT_EQ(hbs[0].first.autopilot, mav::MavAutopilot::invalid);
  EXPECT_EQ(rig.ac.log[0].frame.sysid(), 245);
  EXPECT_EQ(rig.ac.log[0].frame.compid(), 190);
  const auto r = rig.bridge->report(rig.now);
  EXPECT_GE(r.round_trip_time_s, 0.0) << "the fake aircraft answers TIMESYNC at once";
  EXPECT_LT(r.round_trip_time_s, 1e-9);
  EXPECT_TRUE(r.link_up);
  EXPECT_EQ(r.telemetry_loss_ratio, 0.0);
}

TEST_P(D2pEngagement, ReportCountsRateAndSync) {
  Rig rig(config());
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  rig.run(2s);
  const auto r = rig.bridge->report(rig.now);
  EXPECT_NEAR(r.setpoint_rate_hz, 30.0, 1.0);
  EXPECT_EQ(r.engagement, EngagementState::engaged);
  EXPECT_TRUE(r.aircraft_armed);
  EXPECT_EQ(r.sync_position_error_m, 0.0) << "the twin (with the offset) is where the aircraft is";
  rig.ac.position.x() += 2.0F;
  rig.step();
  EXPECT_NEAR(rig.bridge->report(rig.now).sync_position_error_m, 2.0, 1e-5);
}

TEST(D2pTelemetry, FramesBecomeTheAircraftState) {
  Rig rig;
  mav::AttitudeQuaternion q;
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  q.q1 = static_cast<float>(yaw90.w());
  q.q4 = static_cast<float>(yaw90.z());
  q.rollspeed = 0.1F;
  q.yawspeed = -0.2F;
  rig.ac.queue(q);
  mav::ExtendedSysState es;
  es.vtol_state = mav::MavVtolState::mc;
  es.landed_state = mav::MavLandedState::in_air;
  rig.ac.queue(es);
  mav::BatteryStatus b;
  b.voltages.fill(0xFFFF);
  b.voltages[0] = 22200;
  b.current_battery = 1550;
  b.current_consumed = 1200;
  b.battery_remaining = 80;
  rig.ac.queue(b);
  mav::VfrHud hud;
  hud.airspeed = 12.5F;
  rig.ac.queue(hud);
  mav::HomePosition home;
  home.latitude = 354000000;
  home.longitude = 1382600000;
  home.altitude = 100000;
  rig.ac.queue(home);
  rig.ac.armed = true;
  rig.ac.custom_mode = mav::encode_px4_custom_mode(mav::px4_mode::auto_loiter);
  rig.step();

  const d2p::AircraftState& a = rig.bridge->aircraft();
  EXPECT_NEAR(d2p::yaw_of(a.attitude), std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(a.body_rates_radps.x(), 0.1, 1e-6);
  EXPECT_NEAR(a.body_rates_radps.z(), -0.2, 1e-6);
  EXPECT_EQ(a.vtol_phase, d2p::VtolPhase::multicopter);
  EXPECT_EQ(a.landed_state, d2p::LandedState::in_air);
  EXPECT_NEAR(a.battery_voltage_v, 22.2, 1e-9);
  EXPECT_NEAR(a.battery_current_a, 15.5, 1e-9);
  EXPECT_NEAR(a.battery_consumed_ah, 1.2, 1e-9);
  EXPECT_NEAR(a.battery_state_of_charge, 0.8, 1e-9);
  EXPECT_NEAR(a.airspeed_mps, 12.5, 1e-6);
  EXPECT_TRUE(a.has_origin);
  EXPECT_NEAR(a.origin_latitude_rad, 35.4 * std::numbers::pi / 180, 1e-9);
  EXPECT_NEAR(a.origin_altitude_amsl_m, 100.0, 1e-9);
  EXPECT_TRUE(a.armed);
  EXPECT_EQ(a.flight_mode, d2p::FlightMode::hold);
  EXPECT_EQ(a.position_ned_m, Eigen::Vector3d(5, -2, 0));
  EXPECT_FALSE(rig.out.states.empty()) << "each telemetry update is reported";
  EXPECT_EQ(d2p::flight_mode_of(mav::encode_px4_custom_mode(mav::px4_mode::offboard)), d2p::FlightMode::offboard);
  EXPECT_EQ(d2p::flight_mode_of(mav::encode_px4_custom_mode(mav::px4_mode::auto_land)), d2p::FlightMode::land);
}

TEST(D2pTelemetry, FramesFromOtherSystemsAreIgnored) {
  Rig rig;
  vdt::mavlink::Sender other(7, 1);
  mav::LocalPositionNed p;
  p.x = 99.0F;
  const auto f = other.encode(p);
  rig.bridge->on_datagram(f.bytes(), rig.now, rig.out);
  EXPECT_FALSE(rig.bridge->aircraft().has_position);
  EXPECT_FALSE(rig.bridge->report(rig.now).link_up);
}

TEST(D2pBridge, RejectsBadConfiguration) {
  const d2p::Instant t{};
  d2p::BridgeConfig c;
  c.stream_rate_hz = 1.0;
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
  c = {};
  c.own_system = 1;
  c.own_component = 1;
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
  c = {};
  c.type_mask = 0x0DC7;
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
  c = {};
  c.stale_threshold = 0ms;
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
  c = {};
  c.twin_arrival_grace = 0.5;  // the fallback would fall into the next slot's window
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
  c.twin_arrival_grace = std::nan("");
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
  c = {};
  c.setpoint_trigger = static_cast<d2p::SetpointTrigger>(7);
  EXPECT_THROW(d2p::Bridge(c, t), d2p::D2pError);
}

// The lead applies only while the aircraft is flown (not while setpoints merely prove life before Offboard),
// and the led setpoint still goes through the firmware envelope.
TEST_P(D2pEngagement, LeadsTheTwinOnlyWhileTheAircraftIsFlown) {
  d2p::BridgeConfig c = config();
  c.lead.mode = d2p::LeadMode::fixed;
  c.lead.lead_s = 0.4;
  Rig rig(c);
  rig.twin.velocity_ned_mps = {1, 0, 0};  // moving, but the position is held fixed: no acceleration
  rig.healthy();
  rig.run(100ms);
  rig.engage();
  rig.run(300ms);
  ASSERT_EQ(rig.bridge->engagement(), EngagementState::streaming);
  EXPECT_FLOAT_EQ(rig.ac.received<mav::SetPositionTargetLocalNed>().back().first.x, 5.0F) << "no lead before Offboard";
  ASSERT_TRUE(rig.run_until(EngagementState::engaged));
  rig.step();
  const auto led = rig.ac.received<mav::SetPositionTargetLocalNed>().back().first;
  EXPECT_NEAR(led.x, 5.0 + 1.0 * 0.4, 1e-5) << "the twin's position 0.4 s ahead, with the offset";
  EXPECT_FLOAT_EQ(led.vx, 1.0F);
  EXPECT_DOUBLE_EQ(rig.bridge->report(rig.now).lead_s, 0.4);

  // A lead that would ask for more than the firmware's position lead is clamped like any setpoint.
  rig.twin.velocity_ned_mps = {10, 0, 0};
  rig.step();
  const auto clamped = rig.ac.received<mav::SetPositionTargetLocalNed>().back().first;
  const Eigen::Vector3f from_aircraft = Eigen::Vector3f(clamped.x, clamped.y, clamped.z) - rig.ac.position;
  EXPECT_LE(from_aircraft.head<2>().norm(), c.limits.max_horizontal_lead_m + 1e-4);
  EXPECT_LE(clamped.vx, c.limits.max_horizontal_speed_mps);
}

// The twin host's clock 10 s ahead, then set right (a 10 s step back): the states go on in sequence, so the
// bridge takes the new stamps instead of dropping every state until the clock catches up, and stays engaged.
// A sample that is merely older (reordered, repeated) is still dropped.
TEST_P(D2pEngagement, TakesTheTwinClockSteppingBackAndGoesOn) {
  Rig rig(config());
  rig.twin_clock_offset_ns = 10'000'000'000;
  ASSERT_TRUE(rig.engage_fully());
  rig.run(1s);
  ASSERT_EQ(rig.bridge->engagement(), EngagementState::engaged);
  rig.twin_clock_offset_ns = 0;
  const std::size_t before = rig.out.setpoints.size();
  rig.run(2s);
  EXPECT_EQ(rig.bridge->engagement(), EngagementState::engaged);
  EXPECT_GE(rig.out.setpoints.size() - before, 58U) << "the stream went on at 30 Hz";
  EXPECT_TRUE(rig.out.has_event("twin.clock_step"));
  EXPECT_EQ(rig.bridge->report(rig.now).twin_clock_steps, 1U);
  ASSERT_TRUE(rig.bridge->newest_twin());
  EXPECT_EQ(rig.bridge->newest_twin()->stamp_ns, rig.twin.stamp_ns);

  d2p::TwinSample old = rig.twin;
  old.stamp_ns -= 50'000'000;
  old.sequence -= 5;
  rig.bridge->on_twin_state(old, rig.now, rig.out);
  EXPECT_EQ(rig.bridge->newest_twin()->stamp_ns, rig.twin.stamp_ns) << "an older sample is still dropped";
  d2p::TwinSample earlier_run = rig.twin;  // far older but not next in sequence: not a clock step either
  earlier_run.stamp_ns -= 20'000'000'000;
  earlier_run.sequence -= 100;
  rig.bridge->on_twin_state(earlier_run, rig.now, rig.out);
  EXPECT_EQ(rig.bridge->newest_twin()->stamp_ns, rig.twin.stamp_ns);
  EXPECT_EQ(rig.bridge->report(rig.now).twin_clock_steps, 1U);
}

INSTANTIATE_TEST_SUITE_P(Triggers, D2pEngagement,
                         ::testing::Values(d2p::SetpointTrigger::timer, d2p::SetpointTrigger::twin_arrival),
                         [](const ::testing::TestParamInfo<d2p::SetpointTrigger>& i) { return d2p::to_string(i.param); });
