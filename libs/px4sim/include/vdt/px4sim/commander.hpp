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
#include "vdt/px4sim/nav_state.hpp"
#include "vdt/px4sim/params.hpp"
#include "vdt/px4sim/setpoint.hpp"

namespace vdt::px4sim {

struct StatusMessage {
  mavlink::MavSeverity severity = mavlink::MavSeverity::info;
  std::string text;
};

class Commander {
 public:
  Commander(const Px4Params& params, Autopilot& autopilot);

  // COMPONENT_ARM_DISARM, DO_SET_MODE, NAV_TAKEOFF, NAV_LAND, NAV_RETURN_TO_LAUNCH, DO_VTOL_TRANSITION.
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
};

}  // namespace vdt::px4sim
