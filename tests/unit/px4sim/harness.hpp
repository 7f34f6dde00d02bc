#pragma once
// A scripted autopilot and a ground station talking to a Px4Node through frames, with a fake clock: the
// PX4 rules are tested at the MAVLink interface without sockets, dynamics or sleeps.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "vdt/mavlink/mavlink.hpp"
#include "vdt/px4sim/commander.hpp"
#include "vdt/px4sim/px4_node.hpp"

namespace vdt::px4sim::testing {

namespace ml = vdt::mavlink;

class FakeAutopilot final : public Autopilot {
 public:
  bool arm() override {
    ++arm_calls;
    if (!landed_flag || refuse_arm) return false;
    armed_flag = true;
    last_call = "arm";
    return true;
  }
  void disarm() override {
    armed_flag = false;
    last_call = "disarm";
  }
  bool armed() const override { return armed_flag; }
  bool landed() const override { return landed_flag; }
  void hold() override { last_call = "hold"; }
  void takeoff(double altitude_m) override {
    last_call = "takeoff";
    takeoff_altitude = altitude_m;
  }
  void land() override { last_call = "land"; }
  void go_to(const Eigen::Vector3d& p) override {
    last_call = "go_to";
    goal = p;
  }
  void set_offboard(const control::OffboardSetpoint& s) override {
    last_call = "offboard";
    offboard = s;
  }
  bool transition_to_fw() override {
    last_call = "to_fw";
    return true;
  }
  void transition_to_mc() override { last_call = "to_mc"; }
  ml::MavVtolState vtol_state() const override { return ml::MavVtolState::mc; }
  vehicle::Kp2Inputs update(const control::VehicleState&, double) override { return {}; }
  control::OffboardSetpoint target() const override { return offboard; }
  double collective() const override { return 0.0; }

  bool armed_flag = false;
  bool landed_flag = true;
  bool refuse_arm = false;
  int arm_calls = 0;
  std::string last_call;
  double takeoff_altitude = 0.0;
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
  control::OffboardSetpoint offboard{};
};

// Every frame of type M among `frames`, decoded.
template <class M>
std::vector<M> decoded(const std::vector<ml::Frame>& frames) {
  std::vector<M> out;
  for (const auto& f : frames) {
    if (auto m = ml::decode<M>(f)) out.push_back(*m);
  }
  return out;
}

inline control::VehicleState ground_state(double t, double z = 0.0) {
  control::VehicleState s;
  s.time_s = t;
  s.position_ned = Eigen::Vector3d(0.0, 0.0, z);
  return s;
}

inline ml::SetPositionTargetLocalNed velocity_setpoint(double vx, double vy, double vz) {
  ml::SetPositionTargetLocalNed sp;
  sp.coordinate_frame = ml::MavFrame::local_ned;
  sp.type_mask = ml::typemask::velocity_yaw;
  sp.vx = static_cast<float>(vx);
  sp.vy = static_cast<float>(vy);
  sp.vz = static_cast<float>(vz);
  return sp;
}

inline ml::CommandLong command(ml::MavCmd cmd, float p1 = 0, float p2 = 0, float p3 = 0, float p7 = 0) {
  ml::CommandLong c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = cmd;
  c.param1 = p1;
  c.param2 = p2;
  c.param3 = p3;
  c.param7 = p7;
  return c;
}

struct Harness {
  explicit Harness(Px4Params params = {}, std::optional<SigningOptions> signing = std::nullopt)
      : commander(params, autopilot), node(commander, std::move(signing)) {}

  // Sends one message from the ground station at `now`; returns the replies.
  template <class M>
  std::vector<ml::Frame> send(const M& msg, double now) {
    return send_frame(gcs.encode(msg), now);
  }
  std::vector<ml::Frame> send_frame(const ml::Frame& f, double now) {
    std::vector<ml::Frame> out;
    node.receive(f.bytes(), now, out);
    return out;
  }

  // The COMMAND_ACK result for a command, or nullopt when none came back.
  std::optional<ml::MavResult> ack(const ml::CommandLong& c, double now) {
    for (const ml::Frame& f : send(c, now)) {
      if (auto a = ml::decode<ml::CommandAck>(f)) {
        EXPECT_EQ(a->command, c.command);
        EXPECT_EQ(a->target_system, gcs.sysid());
        EXPECT_EQ(a->target_component, gcs.compid());
        return a->result;
      }
    }
    return std::nullopt;
  }

  // Steps the commander at `rate_hz` from t0 to t1 with the vehicle at z (setpoints optional each step).
  void run(double t0, double t1, double rate_hz, bool stream, double z = 0.0) {
    const double dt = 1.0 / rate_hz;
    for (double t = t0; t < t1 - 1e-9; t += dt) {
      if (stream) send(velocity_setpoint(0.0, 0.0, -1.0), t);
      commander.update(ground_state(t, z), dt, t);
    }
  }

  // Frames the node emits at `now` (telemetry due and status texts).
  std::vector<ml::Frame> emit(double now, const VehicleSnapshot& s = {}) {
    std::vector<ml::Frame> out;
    node.emit(now, s, out);
    return out;
  }

  // Arms in Offboard with a running stream at t in [0, 1).
  void arm_in_offboard() {
    run(0.0, 1.0, 20.0, true);
    ASSERT_EQ(ack(ml::make_px4_set_mode(ml::px4_mode::offboard, false, 1, 1), 1.0), ml::MavResult::accepted);
    ASSERT_EQ(ack(command(ml::MavCmd::component_arm_disarm, 1.0F), 1.0), ml::MavResult::accepted);
  }

  FakeAutopilot autopilot;
  Commander commander;
  Px4Node node;
  ml::Sender gcs{255, 190};
};

}  // namespace vdt::px4sim::testing
