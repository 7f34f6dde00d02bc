// Offboard rules of the PX4 stand-in (px4.md): proof of life before the switch, every accepted setpoint counts
// in any mode, the loss failsafe after COM_OF_LOSS_T with the configured action, frame and type_mask rules,
// the firmware speed limits, takeoff only on an upward setpoint, and the auto-disarm timers. Fake clock.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "harness.hpp"
#include "vdt/propulsion/propulsion_system.hpp"
#include "vdt/px4sim/control_autopilot.hpp"
#include "vdt/px4sim/errors.hpp"

namespace vdt::px4sim::testing {
namespace {

using ml::MavCmd;
using ml::MavResult;
namespace tm = ml::typemask;

ml::CommandLong offboard_mode() { return ml::make_px4_set_mode(ml::px4_mode::offboard, false, 1, 1); }

TEST(Px4SimOffboard, RefusedWithoutStreamAcceptedWithOne) {
  Harness h;
  EXPECT_EQ(h.ack(offboard_mode(), 0.0), MavResult::temporarily_rejected);
  EXPECT_EQ(h.commander.nav_state(), NavState::kPosctl);
  // One setpoint is not a stream; neither is a 1 Hz trickle (below the 2 Hz minimum).
  h.send(velocity_setpoint(0, 0, -1), 0.0);
  EXPECT_EQ(h.ack(offboard_mode(), 0.01), MavResult::temporarily_rejected);
  h.send(velocity_setpoint(0, 0, -1), 1.0);
  EXPECT_EQ(h.ack(offboard_mode(), 1.01), MavResult::temporarily_rejected);
  // 20 Hz for a second: accepted; a stream that stopped 0.6 s ago no longer counts.
  h.run(1.0, 2.0, 20.0, true);
  EXPECT_TRUE(h.commander.stream_active(2.0));
  EXPECT_FALSE(h.commander.stream_active(2.6));
  EXPECT_EQ(h.ack(offboard_mode(), 2.6), MavResult::temporarily_rejected);
  EXPECT_EQ(h.ack(offboard_mode(), 2.0), MavResult::accepted);
  EXPECT_EQ(h.commander.nav_state(), NavState::kOffboard);
}

TEST(Px4SimOffboard, SetpointsAreProofOfLifeInAnyModeButActedOnOnlyInOffboard) {
  Harness h;
  h.commander.update(ground_state(0.0), 0.05, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  ASSERT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, true, 1, 1), 0.0), MavResult::accepted);
  h.autopilot.landed_flag = false;
  h.run(0.0, 1.0, 20.0, true, -5.0);
  EXPECT_EQ(h.autopilot.last_call, "hold");  // streamed in Hold: not flown
  EXPECT_EQ(h.node.counters().setpoints_accepted, 20U);
  // time_boot_ms is ignored: a stale or future stamp still counts.
  ml::SetPositionTargetLocalNed sp = velocity_setpoint(1.0, 0.0, 0.0);
  sp.time_boot_ms = 4'000'000'000U;
  h.send(sp, 1.0);
  EXPECT_EQ(h.ack(offboard_mode(), 1.0), MavResult::accepted);
  EXPECT_EQ(h.autopilot.last_call, "offboard");
  EXPECT_DOUBLE_EQ(h.autopilot.offboard.velocity_ned.x(), 1.0);
}

TEST(Px4SimOffboard, SetpointsForOtherTargetsAreNoProofOfLife) {
  Harness h;
  for (int i = 0; i < 20; ++i) {
    ml::SetPositionTargetLocalNed sp = velocity_setpoint(0, 0, -1);
    sp.target_system = 7;
    h.send(sp, i * 0.05);
  }
  EXPECT_EQ(h.node.counters().ignored_target, 20U);
  EXPECT_EQ(h.ack(offboard_mode(), 1.0), MavResult::temporarily_rejected);
}

class LossAction : public ::testing::TestWithParam<std::pair<OffboardLossAction, NavState>> {};

TEST_P(LossAction, FailsafeOneLossTimeAfterTheStreamStops) {
  Px4Params p;
  p.of_loss_action = GetParam().first;
  Harness h(p);
  h.arm_in_offboard();
  h.autopilot.landed_flag = false;  // flying
  h.run(1.0, 3.0, 20.0, true, -5.0);
  ASSERT_EQ(h.commander.nav_state(), NavState::kOffboard);
  // Last setpoint at 2.95 s. Still Offboard up to 2.95 + COM_OF_LOSS_T, out of it right after.
  const double last = 2.95;
  for (double t = 3.0; t <= last + p.of_loss_timeout_s - 0.01; t += 0.01) {
    h.commander.update(ground_state(t, -5.0), 0.01, t);
    ASSERT_EQ(h.commander.nav_state(), NavState::kOffboard) << "t=" << t;
  }
  const double after = last + p.of_loss_timeout_s + 0.01;
  h.commander.update(ground_state(after, -5.0), 0.01, after);
  EXPECT_EQ(h.commander.nav_state(), GetParam().second);
  EXPECT_TRUE(h.commander.failsafe());
  const auto frames = h.emit(after);
  bool said = false;
  for (const auto& f : frames) {
    if (auto hb = ml::decode<ml::Heartbeat>(f)) {
      EXPECT_EQ(hb->custom_mode, custom_mode(GetParam().second));
      EXPECT_EQ(hb->system_status, ml::MavState::critical);
    }
    if (auto t = ml::decode<ml::Statustext>(f)) {
      said = said || t->text_view().find("Failsafe") != std::string_view::npos;
    }
  }
  EXPECT_TRUE(said);
  // Setpoints alone do not bring it back; the operator must switch again.
  h.run(after, after + 1.0, 20.0, true, -5.0);
  EXPECT_EQ(h.commander.nav_state(), GetParam().second);
  EXPECT_EQ(h.ack(offboard_mode(), after + 1.0), MavResult::accepted);
  EXPECT_FALSE(h.commander.failsafe());
}

INSTANTIATE_TEST_SUITE_P(Actions, LossAction,
                         ::testing::Values(std::pair{OffboardLossAction::kHold, NavState::kLoiter},
                                           std::pair{OffboardLossAction::kLand, NavState::kLand},
                                           std::pair{OffboardLossAction::kReturn, NavState::kReturn}));

TEST(Px4SimOffboard, LossTimeIsConfigurable) {
  Px4Params p;
  p.of_loss_timeout_s = 3.0;
  Harness h(p);
  h.arm_in_offboard();
  h.autopilot.landed_flag = false;
  h.commander.update(ground_state(3.9, -5.0), 0.01, 3.9);  // last setpoint 0.95 s: 2.95 s ago
  EXPECT_EQ(h.commander.nav_state(), NavState::kOffboard);
  h.commander.update(ground_state(3.96, -5.0), 0.01, 3.96);
  EXPECT_EQ(h.commander.nav_state(), NavState::kLoiter);
}

TEST(Px4SimSetpoint, FrameAndTypeMaskRules) {
  ml::SetPositionTargetLocalNed m = velocity_setpoint(1.0, 2.0, -0.5);
  m.x = 10.0F;  // ignored by the mask
  auto d = decode_setpoint(m, 0.0);
  ASSERT_TRUE(d.setpoint.has_value());
  EXPECT_TRUE(std::isnan(d.setpoint->position_ned.x()));
  EXPECT_TRUE(std::isnan(d.setpoint->acceleration_ned.z()));
  EXPECT_TRUE(std::isnan(d.setpoint->yaw_rate_rad_s));
  EXPECT_DOUBLE_EQ(d.setpoint->yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(d.setpoint->velocity_ned.y(), 2.0);
  // Frames other than LOCAL_NED / BODY_NED are rejected.
  for (auto f : {ml::MavFrame::local_offset_ned, ml::MavFrame::body_offset_ned, ml::MavFrame::body_frd,
                 ml::MavFrame::local_enu, ml::MavFrame::global}) {
    m.coordinate_frame = f;
    EXPECT_EQ(decode_setpoint(m, 0.0).reject, SetpointReject::kFrame);
  }
  // Only yaw left: rejected.
  m = velocity_setpoint(0, 0, 0);
  m.type_mask = tm::position_ignore | tm::velocity_ignore | tm::acceleration_ignore | tm::yaw_rate_ignore;
  EXPECT_EQ(decode_setpoint(m, 0.0).reject, SetpointReject::kNothingUsable);
  // FORCE_SET with an acceleration: rejected; FORCE_SET without one is harmless.
  m.type_mask = tm::position_ignore | tm::velocity_ignore | tm::force_set | tm::yaw_rate_ignore;
  EXPECT_EQ(decode_setpoint(m, 0.0).reject, SetpointReject::kForceWithAcceleration);
  m.type_mask = tm::position_velocity_yaw | tm::force_set;
  EXPECT_TRUE(decode_setpoint(m, 0.0).setpoint.has_value());
  // Supported combinations: position; velocity; acceleration; position + velocity; all three.
  for (std::uint16_t mask : {tm::position_yaw, tm::velocity_yaw, tm::velocity_yaw_rate, tm::position_velocity_yaw,
                             std::uint16_t(tm::position_ignore | tm::velocity_ignore | tm::yaw_rate_ignore),
                             std::uint16_t(tm::yaw_rate_ignore)}) {
    m.type_mask = mask;
    EXPECT_TRUE(decode_setpoint(m, 0.0).setpoint.has_value()) << mask;
  }
  // BODY_NED: the position is dropped and the velocity turned by the vehicle's yaw (90 deg: forward = east).
  m = velocity_setpoint(2.0, 0.0, -1.0);
  m.coordinate_frame = ml::MavFrame::body_ned;
  m.type_mask = tm::position_velocity_yaw;
  m.x = 5.0F;
  d = decode_setpoint(m, std::numbers::pi / 2);
  ASSERT_TRUE(d.setpoint.has_value());
  EXPECT_FALSE(d.setpoint->has_position());
  EXPECT_NEAR(d.setpoint->velocity_ned.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.setpoint->velocity_ned.y(), 2.0, 1e-12);
  EXPECT_NEAR(d.setpoint->velocity_ned.z(), -1.0, 1e-12);
  m.type_mask = tm::position_yaw;  // position only, in BODY_NED: nothing usable
  EXPECT_EQ(decode_setpoint(m, 0.0).reject, SetpointReject::kNothingUsable);
}

TEST(Px4SimSetpoint, RejectedSetpointsAreNoProofOfLife) {
  Harness h;
  for (int i = 0; i < 20; ++i) {
    ml::SetPositionTargetLocalNed sp = velocity_setpoint(0, 0, -1);
    sp.coordinate_frame = ml::MavFrame::local_enu;
    h.send(sp, i * 0.05);
  }
  EXPECT_EQ(h.node.counters().setpoints_rejected, 20U);
  EXPECT_EQ(h.ack(offboard_mode(), 1.0), MavResult::temporarily_rejected);
}

TEST(Px4SimSetpoint, FirmwareSpeedLimits) {
  Px4Params p;  // 3 m/s horizontal, 3 up, 1.5 down
  control::OffboardSetpoint s;
  s.velocity_ned = Eigen::Vector3d(6.0, 8.0, 5.0);
  control::OffboardSetpoint l = limit_speed(s, p);
  EXPECT_NEAR(l.velocity_ned.head<2>().norm(), 3.0, 1e-12);
  EXPECT_NEAR(l.velocity_ned.y() / l.velocity_ned.x(), 8.0 / 6.0, 1e-12);  // direction kept
  EXPECT_DOUBLE_EQ(l.velocity_ned.z(), 1.5);
  s.velocity_ned = Eigen::Vector3d(1.0, control::kNaN, -9.0);
  l = limit_speed(s, p);
  EXPECT_DOUBLE_EQ(l.velocity_ned.x(), 1.0);
  EXPECT_TRUE(std::isnan(l.velocity_ned.y()));
  EXPECT_DOUBLE_EQ(l.velocity_ned.z(), -3.0);
  // Through the node: the autopilot receives the limited setpoint.
  Harness h;
  h.arm_in_offboard();
  h.send(velocity_setpoint(10.0, 0.0, -10.0), 1.05);
  EXPECT_EQ(h.autopilot.last_call, "offboard");
  EXPECT_DOUBLE_EQ(h.autopilot.offboard.velocity_ned.x(), 3.0);
  EXPECT_DOUBLE_EQ(h.autopilot.offboard.velocity_ned.z(), -3.0);
  // Position setpoints are limited in the controller's position loop, which gets the same limits.
  const control::ControlGains g = gains_with_limits(control::ControlGains{}, p);
  EXPECT_DOUBLE_EQ(g.mc.position.xy_vel_max, 3.0);
  EXPECT_DOUBLE_EQ(g.mc.position.z_vel_max_up, 3.0);
  EXPECT_DOUBLE_EQ(g.mc.position.z_vel_max_down, 1.5);
}

TEST(Px4SimOffboard, OnTheGroundOnlyAnUpwardSetpointTakesOff) {
  Harness h;
  h.run(0.0, 1.0, 20.0, true);
  ASSERT_EQ(h.ack(offboard_mode(), 1.0), MavResult::accepted);
  h.send(velocity_setpoint(1.0, 0.0, 0.0), 1.0);  // level: stays on the ground
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 1.0), MavResult::accepted);
  EXPECT_EQ(h.autopilot.last_call, "hold");
  h.send(velocity_setpoint(0.0, 0.0, 0.5), 1.05);  // down: still on the ground
  EXPECT_EQ(h.autopilot.last_call, "hold");
  h.send(velocity_setpoint(0.0, 0.0, -0.5), 1.1);  // up: flies
  EXPECT_EQ(h.autopilot.last_call, "offboard");
  ml::SetPositionTargetLocalNed above = velocity_setpoint(0, 0, 0);
  above.type_mask = tm::position_yaw;
  above.z = -3.0F;
  h.autopilot.last_call.clear();
  h.send(above, 1.15);
  EXPECT_EQ(h.autopilot.last_call, "offboard");
}

TEST(Px4SimOffboard, ControllerSpoolsOnlyForAnUpwardSetpoint) {
  // The real controller behind the interface, on the ground: rotors idle unless the setpoint leads up.
  const propulsion::PropulsionParams prop{};
  ControlAutopilot ap(gains_with_limits(control::ControlGains{}, Px4Params{}), prop);
  Commander c(Px4Params{}, ap);
  Px4Node node(c);
  ml::Sender gcs(255, 190);
  std::vector<ml::Frame> out;
  control::VehicleState s = ground_state(0.0, -0.18);
  double thrust = 0.0;
  for (int i = 0; i < 40; ++i) {
    const double t = i * 0.05;
    s.time_s = t;
    node.receive(gcs.encode(velocity_setpoint(0.0, 0.0, 0.0)).bytes(), t, out);
    c.update(s, 0.05, t);
  }
  node.receive(gcs.encode(offboard_mode()).bytes(), 2.0, out);
  node.receive(gcs.encode(command(MavCmd::component_arm_disarm, 1.0F)).bytes(), 2.0, out);
  ASSERT_TRUE(c.armed());
  ASSERT_EQ(c.nav_state(), NavState::kOffboard);
  for (int i = 0; i < 10; ++i) {
    const double t = 2.0 + i * 0.05;
    s.time_s = t;
    node.receive(gcs.encode(velocity_setpoint(0.0, 0.0, 0.0)).bytes(), t, out);
    const auto in = c.update(s, 0.05, t);
    for (double th : in.throttle) thrust = std::max(thrust, th);
  }
  EXPECT_EQ(thrust, 0.0);
  for (int i = 0; i < 10; ++i) {
    const double t = 2.5 + i * 0.05;
    s.time_s = t;
    node.receive(gcs.encode(velocity_setpoint(0.0, 0.0, -1.0)).bytes(), t, out);
    const auto in = c.update(s, 0.05, t);
    for (double th : in.throttle) thrust = std::max(thrust, th);
  }
  EXPECT_GT(thrust, 0.3);
}

TEST(Px4SimDisarm, PreflightAutoDisarmWithoutTakeoff) {
  Harness h;
  h.commander.update(ground_state(0.0), 0.1, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  h.run(0.0, 9.9, 10.0, false);
  EXPECT_TRUE(h.commander.armed());
  h.run(9.9, 10.1, 10.0, false);
  EXPECT_FALSE(h.commander.armed());
  EXPECT_FALSE(h.autopilot.armed_flag);
}

TEST(Px4SimDisarm, LandAutoDisarmAfterTouchdown) {
  Harness h;
  h.commander.update(ground_state(0.0), 0.1, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  h.autopilot.landed_flag = false;
  h.run(0.0, 30.0, 10.0, false, -5.0);  // 30 s in the air: no preflight disarm there
  EXPECT_TRUE(h.commander.armed());
  h.autopilot.landed_flag = true;  // touchdown at 30 s
  h.run(30.0, 31.9, 10.0, false);
  EXPECT_TRUE(h.commander.armed());
  h.run(31.9, 32.1, 10.0, false);
  EXPECT_FALSE(h.commander.armed());
}

TEST(Px4SimDisarm, TimersAreParameters) {
  Px4Params p;
  p.disarm_preflight_s = -1.0;  // never
  Harness h(p);
  h.commander.update(ground_state(0.0), 0.1, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  h.run(0.0, 60.0, 10.0, false);
  EXPECT_TRUE(h.commander.armed());
  Px4Params bad;
  bad.of_loss_timeout_s = -1.0;
  FakeAutopilot ap;
  EXPECT_THROW((Commander{bad, ap}), Px4ParameterError);
}

}  // namespace
}  // namespace vdt::px4sim::testing
