#pragma once
// PX4's commander, reduced to what a MAVLink peer can observe: arming with its checks and auto-disarm,
// the navigation state and its transitions, Offboard proof of life and the loss failsafe, takeoff and
// return sequencing. Time is passed in (seconds since boot), so tests drive it with a fake clock.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "vdt/control/vehicle_state.hpp"
#include "vdt/mavlink/enums.hpp"
#include "vdt/mavlink/messages_command.hpp"
#include "vdt/px4sim/autopilot.hpp"
#include "vdt/px4sim/mission.hpp"
#include "vdt/px4sim/nav_state.hpp"
#include "vdt/px4sim/params.hpp"
#include "vdt/px4sim/setpoint.hpp"

namespace vdt::px4sim {

struct StatusMessage {
  mavlink::MavSeverity severity = mavlink::MavSeverity::info;
  std::string text;
};

// What the vehicle announces to every link at once (PX4 sends these on all its MAVLink instances).
struct Announcements {
  std::vector<StatusMessage> status;
  std::vector<std::uint16_t> reached;  // MISSION_ITEM_REACHED sequence numbers
};

class Commander {
 public:
  Commander(const Px4Params& params, Autopilot& autopilot);

  // COMPONENT_ARM_DISARM, DO_SET_MODE, NAV_TAKEOFF, NAV_LAND, NAV_RETURN_TO_LAUNCH, DO_VTOL_TRANSITION,
  // MISSION_START.
  // Other commands: UNSUPPORTED (the link layer answers the ones it owns first).
  mavlink::MavResult handle_command(const mavlink::CommandLong& c, double now_s);

  // One SET_POSITION_TARGET_LOCAL_NED (targets already checked). Accepted ones are proof of life in every
  // mode and steer the vehicle only in Offboard. Returns the decode result.
  SetpointReject on_setpoint(const mavlink::SetPositionTargetLocalNed& m, double now_s);

  // One control cycle: failsafes, auto-disarm, mode sequencing, then the autopilot.
  vehicle::Kp2Inputs update(const control::VehicleState& s, double dt, double now_s);

  [[nodiscard]] NavState nav_state() const { return nav_; }
  [[nodiscard]] bool armed() const { return armed_; }
  [[nodiscard]] bool landed() const { return autopilot_.landed(); }
  [[nodiscard]] bool failsafe() const { return failsafe_; }
  // A setpoint stream at >= offboard_min_rate_hz is running now.
  [[nodiscard]] bool stream_active(double now_s) const;
  [[nodiscard]] mavlink::MavLandedState landed_state() const;
  [[nodiscard]] mavlink::MavVtolState vtol_state() const { return autopilot_.vtol_state(); }
  // The target the vehicle is following: the last Offboard setpoint (after the limits) in Offboard, else the
  // autopilot's.
  [[nodiscard]] control::OffboardSetpoint active_target() const;
  [[nodiscard]] std::uint16_t active_type_mask() const;
  [[nodiscard]] const Eigen::Vector3d& home() const { return home_; }
  [[nodiscard]] const Px4Params& params() const { return p_; }
  [[nodiscard]] const Autopilot& autopilot() const { return autopilot_; }

  // STATUSTEXT messages produced since the last call.
  std::vector<StatusMessage> take_status();
  // Status texts and reached mission items since the last call, for every link.
  Announcements take_announcements();

  // Parameters from now on (PARAM_SET): validated first; false (and nothing changed) when they are not valid.
  bool set_params(const Px4Params& p);

  // The mission (MISSION_ITEM_INT as uploaded, already checked by mission_item_problem). A new mission
  // replaces the old one; flown from its first item if the vehicle is in Mission now.
  void store_mission(std::vector<mavlink::MissionItemInt> items);
  [[nodiscard]] const std::vector<mavlink::MissionItemInt>& mission() const { return mission_; }
  [[nodiscard]] std::uint16_t mission_current() const { return mission_seq_; }
  [[nodiscard]] MissionState mission_state() const;
  // MISSION_SET_CURRENT: false when seq is not an item.
  bool set_mission_current(std::uint16_t seq);

 private:
  mavlink::MavResult arm_disarm(const mavlink::CommandLong& c, double now_s);
  mavlink::MavResult set_mode(const mavlink::CommandLong& c, double now_s);
  mavlink::MavResult vtol_transition(const mavlink::CommandLong& c);
  bool arm(bool forced, double now_s);
  void disarm(const std::string& why);
  void set_nav(NavState s, double now_s);
  void apply_nav();
  void status(mavlink::MavSeverity sev, std::string text);
  void sequence_modes();
  void start_mission_item();
  void sequence_mission();
  void mission_item_done();

  Px4Params p_;
  Autopilot& autopilot_;
  NavState nav_ = NavState::kPosctl;
  bool armed_ = false;
  bool failsafe_ = false;
  // Offboard proof of life.
  double last_setpoint_s_ = -1e9;
  double previous_setpoint_s_ = -1e9;
  std::optional<control::OffboardSetpoint> offboard_;
  std::uint16_t offboard_mask_ = 0;
  // Auto-disarm.
  double landed_since_s_ = -1.0;
  bool flown_since_arming_ = false;
  // Where the vehicle is, for takeoff/return sequencing.
  control::VehicleState state_{};
  bool have_state_ = false;
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();
  double takeoff_altitude_m_ = 0.0;
  enum class ReturnPhase : std::uint8_t { kClimb, kCruise, kLand } return_phase_ = ReturnPhase::kClimb;
  std::vector<StatusMessage> status_;
  double now_s_ = 0.0;
  // Mission.
  std::vector<mavlink::MissionItemInt> mission_;
  std::uint16_t mission_seq_ = 0;
  bool mission_started_ = false;
  enum class MissionPhase : std::uint8_t { kClimb, kFly, kHold, kLand, kDone } mission_phase_ = MissionPhase::kDone;
  Eigen::Vector3d mission_target_ = Eigen::Vector3d::Zero();
  double mission_climb_m_ = 0.0;
  double mission_hold_until_s_ = 0.0;
  std::vector<std::uint16_t> reached_;
};

}  // namespace vdt::px4sim
