// What a ground station (QGroundControl) does with a PX4: capabilities, the parameter protocol over the one
// parameter table, and the mission protocol and its flight, at the MAVLink interface with a fake clock.
#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <set>
#include <sstream>

#include "harness.hpp"
#include "vdt/px4sim/mission.hpp"
#include "vdt/px4sim/param_protocol.hpp"

namespace vdt::px4sim::testing {
namespace {

using ml::MavCmd;
using ml::MavResult;

ml::ParamSet param_set(std::string_view name, float value, ml::MavParamType type = ml::MavParamType::real32) {
  ml::ParamSet s;
  s.target_system = 1;
  s.target_component = 1;
  s.param_id = ml::make_id(name);
  s.param_value = value;
  s.param_type = type;
  return s;
}

float int_wire(std::int32_t v) { return std::bit_cast<float>(v); }

TEST(Px4SimGcs, AutopilotVersionOnRequestMessageWithPx4Capabilities) {
  Harness h;
  for (MavCmd how : {MavCmd::request_message, MavCmd::request_autopilot_capabilities}) {
    const auto out = h.send(command(how, how == MavCmd::request_message ? 148.0F : 1.0F), 0.0);
    ASSERT_EQ(out.size(), 2U);
    const auto ack = ml::decode<ml::CommandAck>(out[0]);
    ASSERT_TRUE(ack);
    EXPECT_EQ(ack->result, MavResult::accepted);
    const auto v = ml::decode<ml::AutopilotVersion>(out[1]);
    ASSERT_TRUE(v);
    EXPECT_NE(v->capabilities & ml::capability::mavlink2, 0U);
    EXPECT_NE(v->capabilities & ml::capability::mission_int, 0U);
    EXPECT_NE(v->capabilities & ml::capability::command_int, 0U);
    EXPECT_NE(v->capabilities & ml::capability::param_encode_bytewise, 0U);
    EXPECT_NE(v->capabilities & ml::capability::set_position_target_local_ned, 0U);
    EXPECT_EQ(v->capabilities & ml::capability::ftp, 0U);  // not implemented, not claimed
    EXPECT_EQ(v->flight_sw_version >> 24U, 1U);
    EXPECT_NE(v->uid, 0U);
  }
}

TEST(Px4SimGcs, ParamListStreamsEveryTableEntryWithIndexAndCount) {
  Harness h;
  ml::ParamRequestList req;
  req.target_system = 1;
  req.target_component = 1;
  const auto values = decoded<ml::ParamValue>(h.send(req, 0.0));
  const auto table = px4_param_table();
  ASSERT_EQ(values.size(), table.size());
  std::set<std::uint16_t> indices;
  const Px4Params defaults;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const ml::ParamValue& v = values[i];
    EXPECT_EQ(v.param_count, table.size());
    indices.insert(v.param_index);
    const ParamDef& d = table[v.param_index];
    EXPECT_EQ(ml::id_view(v.param_id), d.name);
    EXPECT_EQ(v.param_type, d.type);
    EXPECT_EQ(decode_param_value(d, v.param_value), static_cast<double>(static_cast<float>(d.default_value)))
        << d.name;
    EXPECT_EQ(d.get(defaults), d.default_value) << d.name;  // Px4Params{} is the table's defaults
  }
  EXPECT_EQ(indices.size(), table.size());
  // The parameters the stand-in uses are all there.
  for (const char* name : {"COM_OF_LOSS_T", "COM_OBL_RC_ACT", "COM_DISARM_LAND", "MPC_XY_VEL_MAX", "MPC_Z_VEL_MAX_UP",
                           "MPC_Z_VEL_MAX_DN", "MPC_LAND_SPEED", "MIS_TAKEOFF_ALT", "RTL_RETURN_ALT", "NAV_ACC_RAD"}) {
    EXPECT_NE(find_param(name), nullptr) << name;
  }
  // Not addressed to us: nothing.
  req.target_system = 7;
  EXPECT_TRUE(h.send(req, 0.0).empty());
}

TEST(Px4SimGcs, ParamReadByNameAndByIndexUnknownGetsNoValue) {
  Harness h;
  ml::ParamRequestRead r;
  r.target_system = 1;
  r.target_component = 1;
  r.param_id = ml::make_id("COM_OBL_RC_ACT");
  r.param_index = -1;
  auto v = decoded<ml::ParamValue>(h.send(r, 0.0));
  ASSERT_EQ(v.size(), 1U);
  EXPECT_EQ(v[0].param_type, ml::MavParamType::int32);
  EXPECT_EQ(std::bit_cast<std::int32_t>(v[0].param_value), 5);  // Hold, byte-wise
  const std::uint16_t index = v[0].param_index;
  r.param_id = {};
  r.param_index = static_cast<std::int16_t>(index);
  v = decoded<ml::ParamValue>(h.send(r, 0.0));
  ASSERT_EQ(v.size(), 1U);
  EXPECT_EQ(ml::id_view(v[0].param_id), "COM_OBL_RC_ACT");
  // A 16-character name (no NUL on the wire) is read whole.
  r.param_index = -1;
  r.param_id = ml::make_id("COM_DISARM_PRFLT");
  v = decoded<ml::ParamValue>(h.send(r, 0.0));
  ASSERT_EQ(v.size(), 1U);
  EXPECT_FLOAT_EQ(v[0].param_value, 10.0F);
  for (ml::ParamRequestRead bad : {r, r}) {
    bad.param_id = ml::make_id("NO_SUCH_PARAM");
    const auto out = h.send(bad, 0.0);
    EXPECT_TRUE(decoded<ml::ParamValue>(out).empty());
    ASSERT_EQ(decoded<ml::Statustext>(out).size(), 1U);
  }
  r.param_index = 999;
  EXPECT_TRUE(decoded<ml::ParamValue>(h.send(r, 0.0)).empty());
}

TEST(Px4SimGcs, ParamSetTakesEffectAndRefusesAsPx4) {
  Harness h;
  // Accepted: the answer holds the value taken, and the commander flies with it from then on.
  auto out = h.send(param_set("COM_OF_LOSS_T", 2.5F), 0.0);
  auto v = decoded<ml::ParamValue>(out);
  ASSERT_EQ(v.size(), 1U);
  EXPECT_EQ(ml::id_view(v[0].param_id), "COM_OF_LOSS_T");
  EXPECT_FLOAT_EQ(v[0].param_value, 2.5F);
  EXPECT_TRUE(decoded<ml::Statustext>(out).empty());
  EXPECT_DOUBLE_EQ(h.commander.params().of_loss_timeout_s, 2.5);
  out = h.send(param_set("COM_OBL_RC_ACT", int_wire(4), ml::MavParamType::int32), 0.0);
  ASSERT_EQ(decoded<ml::ParamValue>(out).size(), 1U);
  EXPECT_EQ(h.commander.params().of_loss_action, OffboardLossAction::kLand);

  // Out of range, not an integer, wrong type, needs a restart: the unchanged value comes back with a reason.
  struct Bad {
    ml::ParamSet set;
    float unchanged;
    const char* why;
  };
  for (const Bad& b : {Bad{param_set("COM_OF_LOSS_T", 100.0F), 2.5F, "outside [0.1, 60]"},
                       Bad{param_set("MPC_XY_VEL_MAX", -1.0F), 3.0F, "outside"},
                       Bad{param_set("COM_OBL_RC_ACT", int_wire(6), ml::MavParamType::int32), int_wire(4), "outside [3, 5]"},
                       Bad{param_set("COM_OBL_RC_ACT", 4.0F), int_wire(4), "type 9"},
                       Bad{param_set("MAV_SYS_ID", int_wire(7), ml::MavParamType::int32), int_wire(1), "next start"},
                       Bad{param_set("COM_OF_LOSS_T", std::numeric_limits<float>::quiet_NaN()), 2.5F, "finite"}}) {
    out = h.send(b.set, 1.0);
    v = decoded<ml::ParamValue>(out);
    ASSERT_EQ(v.size(), 1U) << b.why;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(v[0].param_value), std::bit_cast<std::uint32_t>(b.unchanged)) << b.why;
    const auto texts = decoded<ml::Statustext>(out);
    ASSERT_EQ(texts.size(), 1U) << b.why;
    EXPECT_NE(texts[0].text_view().find(b.why), std::string_view::npos) << texts[0].text_view();
  }
  EXPECT_DOUBLE_EQ(h.commander.params().of_loss_timeout_s, 2.5);
  EXPECT_EQ(h.commander.params().sysid, 1);
  // Unknown: no PARAM_VALUE (PX4 answers nothing), a status text names it.
  out = h.send(param_set("COM_OF_LOS_T", 1.0F), 1.0);
  EXPECT_TRUE(decoded<ml::ParamValue>(out).empty());
  ASSERT_EQ(decoded<ml::Statustext>(out).size(), 1U);
  EXPECT_NE(decoded<ml::Statustext>(out)[0].text_view().find("unknown param: COM_OF_LOS_T"), std::string_view::npos);
  EXPECT_EQ(h.node.param_counters().sets_accepted, 2U);
  EXPECT_EQ(h.node.param_counters().sets_refused, 7U);
}

TEST(Px4SimGcs, ParamSetChangesTheFailsafeFromThenOn) {
  Harness h;
  h.send(param_set("COM_OF_LOSS_T", 2.5F), 0.0);
  h.send(param_set("COM_OBL_RC_ACT", int_wire(4), ml::MavParamType::int32), 0.0);  // Land
  h.arm_in_offboard();
  h.run(1.0, 3.4, 100.0, false);  // 2.4 s without setpoints: still Offboard under the new 2.5 s
  EXPECT_EQ(h.commander.nav_state(), NavState::kOffboard);
  h.run(3.4, 3.7, 100.0, false);
  EXPECT_EQ(h.commander.nav_state(), NavState::kLand);
}

// ---- Missions ----

struct Gcs {
  Harness& h;
  double now = 0.0;

  ml::MissionItemInt waypoint(std::uint16_t seq, double north_m, double east_m, float alt_rel_m, MavCmd cmd = MavCmd::nav_waypoint) {
    ml::MissionItemInt it;
    it.target_system = 1;
    it.target_component = 1;
    it.seq = seq;
    it.frame = ml::MavFrame::global_relative_alt_int;
    it.command = static_cast<std::uint16_t>(cmd);
    it.autocontinue = 1;
    const Eigen::Vector2d g = global_from_local(h.commander.params(), Eigen::Vector2d(north_m, east_m));
    it.x = static_cast<std::int32_t>(std::llround(g.x()));
    it.y = static_cast<std::int32_t>(std::llround(g.y()));
    it.z = alt_rel_m;
    return it;
  }
  // Runs an upload; returns the final MISSION_ACK result.
  std::optional<ml::MavMissionResult> upload(const std::vector<ml::MissionItemInt>& items) {
    ml::MissionCount c;
    c.target_system = 1;
    c.target_component = 1;
    c.count = static_cast<std::uint16_t>(items.size());
    auto out = h.send(c, now);
    for (int guard = 0; guard < 1000; ++guard) {
      if (auto acks = decoded<ml::MissionAck>(out); !acks.empty()) return acks.back().type;
      const auto req = decoded<ml::MissionRequestInt>(out);
      if (req.empty()) return std::nullopt;
      EXPECT_EQ(req.back().target_system, 255);
      out = h.send(items.at(req.back().seq), now);
    }
    return std::nullopt;
  }
  std::vector<ml::MissionItemInt> download() {
    ml::MissionRequestList l;
    l.target_system = 1;
    l.target_component = 1;
    const auto counts = decoded<ml::MissionCount>(h.send(l, now));
    EXPECT_EQ(counts.size(), 1U);
    std::vector<ml::MissionItemInt> items;
    for (std::uint16_t i = 0; !counts.empty() && i < counts[0].count; ++i) {
      ml::MissionRequestInt r;
      r.target_system = 1;
      r.target_component = 1;
      r.seq = i;
      const auto got = decoded<ml::MissionItemInt>(h.send(r, now));
      EXPECT_EQ(got.size(), 1U);
      if (!got.empty()) items.push_back(got[0]);
    }
    ml::MissionAck done;
    done.target_system = 1;
    done.target_component = 1;
    EXPECT_TRUE(h.send(done, now).empty());
    return items;
  }
};

TEST(Px4SimGcs, MissionUploadDownloadClearAndRefusals) {
  Harness h;
  Gcs g{h};
  const std::vector<ml::MissionItemInt> square{g.waypoint(0, 0, 0, 5.0F, MavCmd::nav_takeoff), g.waypoint(1, 10, 0, 5.0F),
                                               g.waypoint(2, 10, 10, 5.0F), g.waypoint(3, 0, 10, 5.0F, MavCmd::nav_land)};
  EXPECT_EQ(g.upload(square), ml::MavMissionResult::accepted);
  const auto back = g.download();
  ASSERT_EQ(back.size(), square.size());
  for (std::size_t i = 0; i < square.size(); ++i) {
    ml::MissionItemInt want = square[i];
    want.target_system = 255;
    want.target_component = 190;
    want.current = i == 0 ? 1 : 0;
    EXPECT_EQ(back[i], want) << i;
  }
  // A bad item ends the upload with its reason and keeps the mission that was there.
  auto bad = square;
  bad[2].command = 178;  // DO_CHANGE_SPEED: not flown here
  EXPECT_EQ(g.upload(bad), ml::MavMissionResult::unsupported);
  bad = square;
  bad[1].frame = ml::MavFrame::local_ned;
  EXPECT_EQ(g.upload(bad), ml::MavMissionResult::unsupported_frame);
  bad = square;
  bad[1].param1 = -1.0F;
  EXPECT_EQ(g.upload(bad), ml::MavMissionResult::invalid_param1);
  EXPECT_EQ(h.commander.mission().size(), square.size());
  // Fence and rally: empty lists, uploads refused.
  ml::MissionRequestList fence;
  fence.target_system = 1;
  fence.mission_type = ml::MavMissionType::fence;
  const auto fc = decoded<ml::MissionCount>(h.send(fence, 0.0));
  ASSERT_EQ(fc.size(), 1U);
  EXPECT_EQ(fc[0].count, 0);
  EXPECT_EQ(fc[0].mission_type, ml::MavMissionType::fence);
  ml::MissionCount rally;
  rally.target_system = 1;
  rally.count = 2;
  rally.mission_type = ml::MavMissionType::rally;
  EXPECT_EQ(decoded<ml::MissionAck>(h.send(rally, 0.0)).at(0).type, ml::MavMissionResult::unsupported);
  // Clear.
  ml::MissionClearAll clear;
  clear.target_system = 1;
  clear.target_component = 1;
  const auto out = h.send(clear, 0.0);
  EXPECT_EQ(decoded<ml::MissionAck>(out).at(0).type, ml::MavMissionResult::accepted);
  EXPECT_EQ(decoded<ml::MissionCurrent>(out).at(0).total, UINT16_MAX);
  EXPECT_TRUE(g.download().empty());
}

TEST(Px4SimGcs, MissionUploadRetriesThenGivesUp) {
  Harness h;
  ml::MissionCount c;
  c.target_system = 1;
  c.count = 2;
  ASSERT_EQ(decoded<ml::MissionRequestInt>(h.send(c, 0.0)).size(), 1U);
  int requests = 1;
  std::optional<ml::MissionAck> ack;
  for (int i = 1; i <= 400 && !ack; ++i) {  // 4 s of silence from the ground
    const auto out = h.emit(i * 0.01);
    requests += static_cast<int>(decoded<ml::MissionRequestInt>(out).size());
    if (auto a = decoded<ml::MissionAck>(out); !a.empty()) ack = a[0];
  }
  EXPECT_EQ(requests, MissionProtocol::kAttempts);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->type, ml::MavMissionResult::operation_cancelled);
  EXPECT_TRUE(h.commander.mission().empty());
}

TEST(Px4SimGcs, AutoMissionFliesTheWaypointsAndReportsEachReached) {
  Harness h;
  Gcs g{h};
  EXPECT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_mission, false, 1, 1), 0.0), MavResult::temporarily_rejected);
  const std::vector<ml::MissionItemInt> items{g.waypoint(0, 10, 0, 5.0F), g.waypoint(1, 10, 10, 6.0F),
                                              g.waypoint(2, 0, 10, 5.0F, MavCmd::nav_land)};
  ASSERT_EQ(g.upload(items), ml::MavMissionResult::accepted);
  ASSERT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_mission, false, 1, 1), 0.0), MavResult::accepted);
  EXPECT_EQ(h.commander.nav_state(), NavState::kMission);
  EXPECT_EQ(h.commander.mission_state(), MissionState::kNotStarted);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  // On the ground: climb first, to the higher of MIS_TAKEOFF_ALT and the first waypoint's 5 m.
  EXPECT_EQ(h.autopilot.last_call, "takeoff");
  EXPECT_DOUBLE_EQ(h.autopilot.takeoff_altitude, 5.0);
  EXPECT_EQ(h.commander.mission_state(), MissionState::kActive);
  h.autopilot.landed_flag = false;
  auto at = [&](double t, Eigen::Vector3d p) {
    control::VehicleState s = ground_state(t, p.z());
    s.position_ned = p;
    h.commander.update(s, 0.01, t);
    return decoded<ml::MissionItemReached>(h.emit(t));
  };
  EXPECT_TRUE(at(1.0, {0, 0, -4.6}).empty());  // climbed (within 0.5 m): now to waypoint 0
  EXPECT_EQ(h.autopilot.last_call, "go_to");
  EXPECT_NEAR(h.autopilot.goal.x(), 10.0, 0.02);
  EXPECT_NEAR(h.autopilot.goal.y(), 0.0, 0.02);
  EXPECT_NEAR(h.autopilot.goal.z(), -5.0, 1e-6);
  EXPECT_TRUE(at(2.0, {7.0, 0, -5.0}).empty());  // 3 m away: NAV_ACC_RAD is 2 m
  auto reached = at(3.0, {8.5, 0.5, -5.2});
  ASSERT_EQ(reached.size(), 1U);
  EXPECT_EQ(reached[0].seq, 0);
  EXPECT_EQ(h.commander.mission_current(), 1);
  EXPECT_NEAR(h.autopilot.goal.y(), 10.0, 0.02);
  EXPECT_NEAR(h.autopilot.goal.z(), -6.0, 1e-6);
  reached = at(4.0, {10.0, 10.0, -6.0});
  ASSERT_EQ(reached.size(), 1U);
  EXPECT_EQ(reached[0].seq, 1);
  // The land item: over the spot at the present height, then down.
  EXPECT_NEAR(h.autopilot.goal.x(), 0.0, 0.02);
  EXPECT_NEAR(h.autopilot.goal.z(), -6.0, 1e-6);
  EXPECT_TRUE(at(5.0, {0.0, 10.0, -6.0}).empty());
  EXPECT_EQ(h.autopilot.last_call, "land");
  EXPECT_EQ(h.commander.landed_state(), ml::MavLandedState::landing);
  h.autopilot.landed_flag = true;
  reached = at(6.0, {0.0, 10.0, 0.0});
  ASSERT_EQ(reached.size(), 1U);
  EXPECT_EQ(reached[0].seq, 2);
  EXPECT_EQ(h.commander.mission_state(), MissionState::kComplete);
  at(8.5, {0.0, 10.0, 0.0});  // COM_DISARM_LAND after the landing
  EXPECT_FALSE(h.commander.armed());
  // MISSION_CURRENT is streamed (1 Hz) with the progress.
  const auto current = decoded<ml::MissionCurrent>(h.emit(20.0));
  ASSERT_EQ(current.size(), 1U);
  EXPECT_EQ(current[0].total, 3);
  EXPECT_EQ(current[0].mission_state, static_cast<std::uint8_t>(MissionState::kComplete));
}

TEST(Px4SimGcs, HoldTimeAndMissionSetCurrent) {
  Harness h;
  Gcs g{h};
  auto wp = g.waypoint(0, 0, 0, 3.0F);
  wp.param1 = 2.0F;  // hold 2 s
  ASSERT_EQ(g.upload({wp, g.waypoint(1, 5, 0, 3.0F)}), ml::MavMissionResult::accepted);
  ml::MissionSetCurrent sc;
  sc.target_system = 1;
  sc.seq = 7;
  auto out = h.send(sc, 0.0);
  EXPECT_EQ(decoded<ml::Statustext>(out).size(), 1U);
  sc.seq = 1;
  out = h.send(sc, 0.0);
  EXPECT_EQ(decoded<ml::MissionCurrent>(out).at(0).seq, 1);
  sc.seq = 0;
  h.send(sc, 0.0);
  ASSERT_EQ(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0), MavResult::accepted);
  h.autopilot.landed_flag = false;  // airborne when the mission starts
  ASSERT_EQ(h.ack(command(MavCmd::mission_start, 0.0F), 0.0), MavResult::accepted);
  control::VehicleState s = ground_state(0.1, -3.0);
  h.commander.update(s, 0.01, 0.1);  // in the air already: straight to the waypoint above
  h.commander.update(s, 0.01, 0.2);
  EXPECT_EQ(h.commander.mission_current(), 0);
  h.commander.update(s, 0.01, 2.0);
  EXPECT_EQ(h.commander.mission_current(), 0);  // 1.9 s of the 2 s hold (reached at 0.1 s)
  h.commander.update(s, 0.01, 2.2);
  EXPECT_EQ(h.commander.mission_current(), 1);
  EXPECT_NEAR(h.autopilot.goal.x(), 5.0, 0.02);
}

// The parameter table in docs/VEHICLE_SIM.md is the table of the code, row for row.
TEST(Px4SimGcs, DocsListEveryParameterAsTheTableDefinesIt) {
  std::ifstream in(VDT_SOURCE_DIR "/docs/VEHICLE_SIM.md");
  ASSERT_TRUE(in) << "docs/VEHICLE_SIM.md";
  std::stringstream doc;
  doc << in.rdbuf();
  for (const ParamDef& d : px4_param_table()) {
    std::ostringstream row;
    row << "| `" << d.name << "` | " << (d.is_integer() ? "int32" : "float") << " | " << d.default_value << " | "
        << d.min << " | " << d.max << " | " << d.unit << " | " << d.description << (d.reboot_required ? " (restart)" : "")
        << " |";
    EXPECT_NE(doc.str().find(row.str()), std::string::npos) << "missing or different row:\n" << row.str();
  }
}

}  // namespace
}  // namespace vdt::px4sim::testing
