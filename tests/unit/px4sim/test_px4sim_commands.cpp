// COMMAND_LONG handling of the PX4 stand-in: every COMMAND_ACK result, target and own-source rules, and the
// telemetry the node streams (HEARTBEAT as a PX4 VTOL, rates, SET_MESSAGE_INTERVAL, REQUEST_MESSAGE, TIMESYNC).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "harness.hpp"

namespace vdt::px4sim::testing {
namespace {

using ml::MavCmd;
using ml::MavResult;

TEST(Px4SimCommands, ArmDisarmParameterRules) {
  Harness h;
  h.commander.update(ground_state(0.0), 0.004, 0.0);
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 0.5F), 0.0), MavResult::denied);  // not exactly 1 or 0
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 2.0F), 0.0), MavResult::denied);
  EXPECT_FALSE(h.commander.armed());
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  EXPECT_TRUE(h.commander.armed());
  EXPECT_TRUE(h.autopilot.armed_flag);
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.1), MavResult::accepted);  // already armed
  EXPECT_EQ(h.autopilot.arm_calls, 1);
  // In the air a plain disarm is refused, a forced one goes through.
  h.autopilot.landed_flag = false;
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 0.0F), 0.2), MavResult::temporarily_rejected);
  EXPECT_TRUE(h.commander.armed());
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 0.0F, ml::kArmDisarmForce), 0.3), MavResult::accepted);
  EXPECT_FALSE(h.commander.armed());
  EXPECT_FALSE(h.autopilot.armed_flag);
}

TEST(Px4SimCommands, DeniedArmingIsTemporarilyRejected) {
  Harness h;
  h.autopilot.refuse_arm = true;
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::temporarily_rejected);
  EXPECT_FALSE(h.commander.armed());
  // Arming in Land is refused by the commander; the force value skips that check.
  h.autopilot.refuse_arm = false;
  ASSERT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_land, false, 1, 1), 0.0), MavResult::accepted);
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.1), MavResult::temporarily_rejected);
  EXPECT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F, ml::kArmDisarmForce), 0.2), MavResult::accepted);
  EXPECT_TRUE(h.commander.armed());
}

TEST(Px4SimCommands, SetModeResults) {
  Harness h;
  EXPECT_EQ(h.commander.nav_state(), NavState::kPosctl);  // PX4's default after boot
  for (auto [mode, nav] : {std::pair{ml::px4_mode::auto_loiter, NavState::kLoiter},
                           std::pair{ml::px4_mode::auto_land, NavState::kLand},
                           std::pair{ml::px4_mode::auto_rtl, NavState::kReturn},
                           std::pair{ml::px4_mode::auto_takeoff, NavState::kTakeoff},
                           std::pair{ml::px4_mode::posctl, NavState::kPosctl}}) {
    EXPECT_EQ(h.ack(ml::make_px4_set_mode(mode, false, 1, 1), 0.0), MavResult::accepted);
    EXPECT_EQ(h.commander.nav_state(), nav);
  }
  // A mode the stand-in cannot fly (Manual), or Mission without a mission, is temporarily rejected; a malformed
  // request denied.
  EXPECT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_mission, false, 1, 1), 0.0),
            MavResult::temporarily_rejected);
  EXPECT_EQ(h.ack(ml::make_px4_set_mode(ml::Px4Mode::of(ml::Px4MainMode::manual), false, 1, 1), 0.0),
            MavResult::temporarily_rejected);
  ml::CommandLong no_custom = ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1);
  no_custom.param1 = 0.0F;
  EXPECT_EQ(h.ack(no_custom, 0.0), MavResult::denied);
  EXPECT_EQ(h.commander.nav_state(), NavState::kPosctl);
}

TEST(Px4SimCommands, TakeoffLandReturnAndTransition) {
  Harness h;
  h.commander.update(ground_state(0.0), 0.004, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  // NAV_TAKEOFF p7 is AMSL: 105 m over a 100 m home is 5 m; NaN falls back to MIS_TAKEOFF_ALT.
  EXPECT_EQ(h.ack(command(MavCmd::nav_takeoff, 0, 0, 0, 105.0F), 0.1), MavResult::accepted);
  EXPECT_EQ(h.commander.nav_state(), NavState::kTakeoff);
  EXPECT_EQ(h.autopilot.last_call, "takeoff");
  EXPECT_DOUBLE_EQ(h.autopilot.takeoff_altitude, 5.0);
  // MC -> FW is denied in Takeoff, Land and Return.
  h.autopilot.landed_flag = false;
  EXPECT_EQ(h.ack(command(MavCmd::do_vtol_transition, 4.0F), 0.2), MavResult::denied);
  // Reaching the altitude ends the takeoff in Hold.
  h.commander.update(ground_state(0.3, -4.6), 0.004, 0.3);
  EXPECT_EQ(h.commander.nav_state(), NavState::kLoiter);
  EXPECT_EQ(h.autopilot.last_call, "hold");
  EXPECT_EQ(h.ack(command(MavCmd::do_vtol_transition, 4.0F), 0.4), MavResult::accepted);
  EXPECT_EQ(h.autopilot.last_call, "to_fw");
  EXPECT_EQ(h.ack(command(MavCmd::do_vtol_transition, 3.0F), 0.4), MavResult::accepted);
  EXPECT_EQ(h.autopilot.last_call, "to_mc");
  EXPECT_EQ(h.ack(command(MavCmd::do_vtol_transition, 7.0F), 0.4), MavResult::denied);
  EXPECT_EQ(h.ack(command(MavCmd::nav_land), 0.5), MavResult::accepted);
  EXPECT_EQ(h.commander.nav_state(), NavState::kLand);
  EXPECT_EQ(h.autopilot.last_call, "land");
  EXPECT_EQ(h.ack(command(MavCmd::do_vtol_transition, 4.0F), 0.6), MavResult::denied);
  EXPECT_EQ(h.ack(command(MavCmd::nav_return_to_launch), 0.7), MavResult::accepted);
  EXPECT_EQ(h.commander.nav_state(), NavState::kReturn);
  EXPECT_EQ(h.autopilot.last_call, "go_to");
  EXPECT_LE(h.autopilot.goal.z(), -h.commander.params().rtl_altitude_m + 1e-9);  // climbs to RTL_RETURN_ALT
  EXPECT_EQ(h.ack(command(MavCmd::do_vtol_transition, 4.0F), 0.8), MavResult::denied);
  // On the ground a transition is refused for now.
  Harness g;
  EXPECT_EQ(g.ack(command(MavCmd::do_vtol_transition, 4.0F), 0.0), MavResult::temporarily_rejected);
}

TEST(Px4SimCommands, UnknownCommandIsUnsupported) {
  Harness h;
  EXPECT_EQ(h.ack(command(MavCmd::do_reposition), 0.0), MavResult::unsupported);
  EXPECT_EQ(h.ack(command(static_cast<MavCmd>(31000)), 0.0), MavResult::unsupported);
}

TEST(Px4SimCommands, OwnSourceAndOtherTargetsAreIgnored) {
  Harness h;
  // Same sysid/compid as the vehicle: no ack, nothing done.
  ml::Sender self(1, 1);
  EXPECT_TRUE(h.send_frame(self.encode(command(MavCmd::component_arm_disarm, 1.0F)), 0.0).empty());
  EXPECT_FALSE(h.commander.armed());
  EXPECT_EQ(h.node.counters().ignored_own_source, 1U);
  // A command for system 2 or component 5 is not ours; 0 is broadcast and is.
  ml::CommandLong other = command(MavCmd::component_arm_disarm, 1.0F);
  other.target_system = 2;
  EXPECT_FALSE(h.ack(other, 0.0).has_value());
  other.target_system = 1;
  other.target_component = 5;
  EXPECT_FALSE(h.ack(other, 0.0).has_value());
  EXPECT_FALSE(h.commander.armed());
  EXPECT_EQ(h.node.counters().ignored_target, 2U);
  other.target_system = 0;
  other.target_component = 0;
  EXPECT_EQ(h.ack(other, 0.0), MavResult::accepted);
  EXPECT_TRUE(h.commander.armed());
  // A sibling component of the same system (e.g. an onboard computer, compid 191) is obeyed.
  ml::Sender companion(1, 191);
  std::vector<ml::Frame> out;
  h.node.receive(companion.encode(command(MavCmd::nav_land)).bytes(), 0.1, out);
  ASSERT_EQ(decoded<ml::CommandAck>(out).size(), 1U);
  EXPECT_EQ(h.commander.nav_state(), NavState::kLand);
}

TEST(Px4SimCommands, CommandIntIsHandledLikeCommandLong) {
  Harness h;
  ml::CommandInt c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = MavCmd::do_set_mode;
  c.param1 = 1;
  c.param2 = 4;
  c.param3 = 3;
  const auto acks = decoded<ml::CommandAck>(h.send(c, 0.0));
  ASSERT_EQ(acks.size(), 1U);
  EXPECT_EQ(acks[0].result, MavResult::accepted);
  EXPECT_EQ(h.commander.nav_state(), NavState::kLoiter);
}

TEST(Px4SimTelemetry, HeartbeatIsAPx4Vtol) {
  Harness h;
  auto hb = decoded<ml::Heartbeat>(h.emit(0.0));
  ASSERT_EQ(hb.size(), 1U);
  EXPECT_EQ(hb[0].autopilot, ml::MavAutopilot::px4);
  EXPECT_EQ(hb[0].type, ml::MavType::vtol_tiltrotor);
  EXPECT_EQ(hb[0].custom_mode, ml::encode_px4_custom_mode(ml::px4_mode::posctl));
  EXPECT_NE(hb[0].base_mode & ml::mode_flag::custom_mode_enabled, 0);
  EXPECT_EQ(hb[0].base_mode & ml::mode_flag::safety_armed, 0);
  EXPECT_EQ(hb[0].system_status, ml::MavState::standby);
  h.commander.update(ground_state(0.0), 0.004, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.1), MavResult::accepted);
  ASSERT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, true, 1, 1), 0.1), MavResult::accepted);
  hb = decoded<ml::Heartbeat>(h.emit(1.0));
  ASSERT_EQ(hb.size(), 1U);
  EXPECT_EQ(hb[0].custom_mode, 0x03040000U);
  EXPECT_NE(hb[0].base_mode & ml::mode_flag::safety_armed, 0);
  EXPECT_EQ(hb[0].system_status, ml::MavState::active);
  // Mode changes are announced.
  Harness t;
  ASSERT_EQ(t.ack(ml::make_px4_set_mode(ml::px4_mode::auto_land, false, 1, 1), 0.0), MavResult::accepted);
  const auto texts = decoded<ml::Statustext>(t.emit(0.0));
  ASSERT_FALSE(texts.empty());
  EXPECT_NE(texts[0].text_view().find("Land"), std::string_view::npos);
}

TEST(Px4SimTelemetry, RatesAndMessageInterval) {
  Harness h;
  std::map<std::uint32_t, int> count;
  for (int i = 0; i < 1000; ++i) {  // 2 s at 500 Hz
    for (const auto& f : h.emit(i * 0.002)) ++count[f.msgid()];
  }
  EXPECT_EQ(count[ml::Heartbeat::kId], 2);
  EXPECT_EQ(count[ml::Attitude::kId], 100);
  EXPECT_EQ(count[ml::LocalPositionNed::kId], 60);
  EXPECT_EQ(count[ml::GlobalPositionInt::kId], 100);
  EXPECT_GT(count[ml::ExtendedSysState::kId], 0);
  EXPECT_GT(count[ml::SysStatus::kId], 0);
  EXPECT_GT(count[ml::BatteryStatus::kId], 0);
  EXPECT_GT(count[ml::AttitudeQuaternion::kId], 0);
  EXPECT_GT(count[ml::PositionTargetLocalNed::kId], 0);
  EXPECT_GT(count[ml::VfrHud::kId], 0);
  // 10 Hz LOCAL_POSITION_NED, ATTITUDE off, an unknown id refused, defaults restored with 0.
  EXPECT_EQ(h.ack(command(MavCmd::set_message_interval, 32.0F, 100000.0F), 2.0), MavResult::accepted);
  EXPECT_EQ(h.ack(command(MavCmd::set_message_interval, 30.0F, -1.0F), 2.0), MavResult::accepted);
  EXPECT_EQ(h.ack(command(MavCmd::set_message_interval, 9999.0F, 100000.0F), 2.0), MavResult::denied);
  count.clear();
  for (int i = 0; i < 500; ++i) {
    for (const auto& f : h.emit(2.0 + i * 0.002)) ++count[f.msgid()];
  }
  EXPECT_EQ(count[ml::LocalPositionNed::kId], 10);
  EXPECT_EQ(count[ml::Attitude::kId], 0);
  EXPECT_EQ(h.ack(command(MavCmd::set_message_interval, 30.0F, 0.0F), 3.0), MavResult::accepted);
  EXPECT_DOUBLE_EQ(*h.node.rates().interval_s(ml::Attitude::kId), 1.0 / 50.0);
}

TEST(Px4SimTelemetry, RequestMessageAndPositionFromHome) {
  Px4Params p;
  p.home_lat_rad = 0.5;
  p.home_lon_rad = 1.0;
  p.home_alt_m = 200.0;
  Harness h(p);
  VehicleSnapshot s;
  s.position_ned = Eigen::Vector3d(100.0, 50.0, -10.0);
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  h.node.rates().set_interval(ml::GlobalPositionInt::kId, -1.0);
  h.emit(0.0, s);
  const auto out = h.send(command(MavCmd::request_message, 33.0F), 0.1);
  ASSERT_EQ(out.size(), 2U);
  ASSERT_TRUE(ml::decode<ml::CommandAck>(out[0]).has_value());
  const auto g = ml::decode<ml::GlobalPositionInt>(out[1]);
  ASSERT_TRUE(g.has_value());
  constexpr double kDeg = 180.0 / std::numbers::pi;
  EXPECT_NEAR(g->lat * 1e-7, (0.5 + 100.0 / 6378137.0) * kDeg, 2e-7);
  EXPECT_NEAR(g->lon * 1e-7, (1.0 + 50.0 / (6378137.0 * std::cos(0.5))) * kDeg, 2e-7);
  EXPECT_EQ(g->alt, 210000);
  EXPECT_EQ(g->relative_alt, 10000);
  EXPECT_EQ(g->hdg, 9000);
  EXPECT_EQ(h.ack(command(MavCmd::request_message, 9999.0F), 0.2), MavResult::denied);
}

TEST(Px4SimTelemetry, TimesyncRequestIsAnswered) {
  Harness h;
  ml::Timesync req;
  req.tc1 = 0;
  req.ts1 = 123456789;
  const auto out = decoded<ml::Timesync>(h.send(req, 2.5));
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].ts1, 123456789);
  EXPECT_EQ(out[0].tc1, 2'500'000'000);
  // A reply (tc1 != 0) is not answered again.
  req.tc1 = 5;
  EXPECT_TRUE(h.send(req, 2.6).empty());
}

}  // namespace
}  // namespace vdt::px4sim::testing
