#pragma once
// Acceleration setpoint -> normalised thrust vector and attitude setpoint (PX4 PositionControl
// _accelerationControl, ControlMath::bodyzToAttitude). Thrust is normalised by the total static thrust of
// the four rotors; the hover thrust maps g to the collective that holds the weight.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct ThrustControlParams {
  double hover_thrust = 0.43;  // MPC_THR_HOVER: 116 N of 4 x 67.3 N
  double thrust_min = 0.10;    // MPC_THR_MIN
  double thrust_max = 0.90;    // MPC_THR_MAX
  double tilt_max_rad = 0.7853981633974483;  // MPC_TILTMAX_AIR 45 deg
  double xy_thrust_margin = 0.05;  // MPC_THR_XY_MARG: horizontal thrust kept even at vertical saturation
  static const ParamSet<ThrustControlParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

struct ThrustSetpoint {
  Eigen::Vector3d thrust_ned = Eigen::Vector3d::Zero();  // normalised, points where the thrust pushes
  double collective = 0.0;                               // |thrust_ned|
  bool z_at_max = false;                                 // vertical thrust saturated (climb demand)
  bool z_at_min = false;                                 // vertical thrust at its minimum (descent demand)
  Eigen::Vector2d acc_xy_produced = Eigen::Vector2d::Zero();  // horizontal acceleration achievable
};

class ThrustControl {
 public:
  explicit ThrustControl(const ThrustControlParams& p);
  ThrustSetpoint thrust(const Eigen::Vector3d& acc_sp_ned) const;
  // Attitude with body z against the thrust and the given heading.
  static Eigen::Quaterniond attitude(const Eigen::Vector3d& thrust_ned, double yaw);
  const ThrustControlParams& params() const { return p_; }

 private:
  ThrustControlParams p_;
};

}  // namespace vdt::control
