#pragma once
// The KP-2 autopilot facade: flight modes, arming and landed state, the VTOL state machine, the multicopter
// and fixed-wing cascades and the allocation. Call update() at a fixed rate with the estimated state.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string_view>
#include <vector>

#include "vdt/control/allocator.hpp"
#include "vdt/control/attitude_control.hpp"
#include "vdt/control/back_transition_brake.hpp"
#include "vdt/control/fw_attitude_control.hpp"
#include "vdt/control/fw_navigator.hpp"
#include "vdt/control/gains.hpp"
#include "vdt/control/l1_guidance.hpp"
#include "vdt/control/land_detector.hpp"
#include "vdt/control/position_control.hpp"
#include "vdt/control/rate_control.hpp"
#include "vdt/control/setpoint.hpp"
#include "vdt/control/tecs.hpp"
#include "vdt/control/thrust_control.hpp"
#include "vdt/control/velocity_control.hpp"
#include "vdt/control/vtol_transition.hpp"

namespace vdt::control {

enum class FlightMode { kHold, kTakeoff, kLand, kVelocity, kPosition, kWaypoints, kOffboard };
std::string_view name(FlightMode m) noexcept;

struct VelocityCommand {
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  double yaw_rad = kNaN;         // absolute heading; NaN: use the yaw rate
  double yaw_rate_rad_s = 0.0;
};

struct PositionCommand {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  double speed_mps = kNaN;  // horizontal speed limit; NaN: modes.default_speed_mps
  double yaw_rad = kNaN;    // NaN: keep the heading
};

struct WaypointCommand {
  std::vector<Eigen::Vector3d> waypoints_ned;
  double speed_mps = kNaN;
};

struct ControllerStatus {
  FlightMode mode = FlightMode::kHold;
  VtolState vtol_state = VtolState::kMultirotor;
  bool armed = false;
  bool landed = true;
  Eigen::Vector3d position_sp = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d velocity_sp = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d acceleration_sp = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude_sp = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_sp = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();
  double collective = 0.0;  // multicopter normalised thrust
  double mc_weight = 1.0;
  double tilt_px4 = 0.0;
  double cross_track_m =
      0.0;  // fixed wing and transitions: from the present line, or outside the loiter circle
  std::size_t waypoint_index = 0;
  FwSetpoint fw_setpoint{};  // fixed wing and transitions: the path, altitude and airspeed flown
  BackTransitionEnd back_transition_end = BackTransitionEnd::kNone;  // of the last back transition
  double back_transition_s = 0.0;                                    // its duration
  AllocationResult allocation{};
};

class FlightController {
 public:
  FlightController(const ControlGains& gains, const propulsion::PropulsionParams& propulsion);

  // Arming is accepted on the ground only (returns false otherwise); disarming always.
  bool arm();
  void disarm();
  // A twin initialised in flight: armed, airborne, holding the position of the next update.
  void start_airborne();
  bool armed() const { return status_.armed; }
  bool landed() const { return land_.landed(); }

  // Every mode also flies in fixed wing (docs/CONTROL.md, "Fixed-wing modes"): hold loiters, velocity gives
  // course, airspeed and climb rate, position and waypoints fly L1 lines and loiter at the end.
  void hold();  // MC: position hold at the next update's position; FW: loiter there
  // Climb to altitude above the arming point, then hold. Throws CommandError outside multicopter flight.
  void takeoff(double altitude_m);
  // Descend at modes.land_speed_mps, disarm on touchdown; in FW (or on the way to it) a back transition
  // first.
  void land();
  void set_velocity(const VelocityCommand& c);
  void go_to(const PositionCommand& c);
  void follow_waypoints(const WaypointCommand& c);  // throws CommandError when empty
  void set_offboard(const OffboardSetpoint& s);     // throws CommandError when it holds nothing
  bool transition_to_fw();  // false unless airborne in MC, and in takeoff or land (PX4)
  bool transition_to_mc();

  // One control cycle. dt > 0 (the control period); throws CommandError on a non-finite state.
  vehicle::Kp2Inputs update(const VehicleState& s, double dt);
  const ControllerStatus& status() const { return status_; }
  const ControlGains& gains() const { return gains_; }
  const ControlAllocator& allocator() const { return allocator_; }

 private:
  struct McSetpoint {
    Eigen::Vector3d position = Eigen::Vector3d::Constant(kNaN);
    Eigen::Vector3d velocity = Eigen::Vector3d::Constant(kNaN);
    Eigen::Vector3d acceleration = Eigen::Vector3d::Constant(kNaN);
    double xy_speed_limit = kNaN;
    double z_up_limit = kNaN;
  };

  void set_mode(FlightMode m);
  McSetpoint mode_setpoint(const VehicleState& s, double dt);
  void update_yaw(double yaw_cmd, double yaw_rate_cmd, double dt);
  double wing_lift_body_z(const VehicleState& s) const;
  FwSetpoint fw_mode_setpoint(const VehicleState& s, double dt);
  double ground_course(const VehicleState& s) const;
  double turn_pitch_offset(const VehicleState& s, double roll) const;
  void reset_controllers();
  vehicle::Kp2Inputs idle_output();

  ControlGains gains_;
  PositionControl position_;
  VelocitySlew slew_;
  VelocityControl velocity_;
  ThrustControl thrust_;
  AttitudeControl attitude_;
  RateControl mc_rate_;
  Tecs tecs_;
  L1Guidance l1_;
  FwNavigator navigator_;
  BackTransitionBrake brake_;
  FwAttitudeControl fw_attitude_;
  RateControl fw_rate_;
  VtolStateMachine vtol_;
  ControlAllocator allocator_;
  LandDetector land_;
  double total_max_thrust_n_;
  ControllerStatus status_{};

  bool capture_pending_ = true;
  bool yaw_captured_ = false;
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();
  bool home_pending_ = true;
  bool airborne_pending_ = false;
  Eigen::Vector3d hold_position_ = Eigen::Vector3d::Zero();
  double takeoff_altitude_ = 0.0;
  VelocityCommand velocity_cmd_{};
  PositionCommand position_cmd_{};
  WaypointCommand waypoints_{};
  OffboardSetpoint offboard_{};
  double yaw_sp_ = 0.0;
  double yaw_rate_ff_ = 0.0;
  bool fw_request_pending_ = false;
  bool mc_request_pending_ = false;
  bool fw_entry_pending_ = true;     // the fixed-wing mode logic re-anchors at the next FW cycle
  double fw_entry_altitude_ = kNaN;  // ... at this altitude (NaN: where it is)
  bool hold_brake_ = false;          // MC hold after a back transition: stop first, then hold
  Eigen::Vector2d last_velocity_ne_ = Eigen::Vector2d::Constant(kNaN);
  Eigen::Vector2d acceleration_ne_ = Eigen::Vector2d::Zero();  // filtered, when the state has none
  double last_airspeed_ = kNaN;
  double airspeed_rate_ = 0.0;
  VtolState last_vtol_ = VtolState::kMultirotor;
  AxisSaturation saturation_{};
};

}  // namespace vdt::control
