#pragma once
// Multicopter position loop (PX4 mc_pos_control): P on the position error to a velocity setpoint.
#include <Eigen/Core>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct PositionControlParams {
  double xy_p = 0.95;            // MPC_XY_P [1/s]
  double z_p = 1.0;              // MPC_Z_P [1/s]
  double xy_vel_max = 12.0;      // MPC_XY_VEL_MAX [m/s]
  double z_vel_max_up = 3.0;     // MPC_Z_VEL_MAX_UP [m/s]
  double z_vel_max_down = 1.5;   // MPC_Z_VEL_MAX_DN [m/s]
  // Velocity setpoint slew (MPC_ACC_HOR, MPC_ACC_UP_MAX, MPC_ACC_DOWN_MAX): steps become ramps with their
  // acceleration as feed-forward, so the velocity integrators do not wind up on every step.
  double acc_hor_max = 3.0;
  double acc_up_max = 4.0;
  double acc_down_max = 3.0;
  static const ParamSet<PositionControlParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;         // throws ControlParameterError
};

// Rate-limits a velocity setpoint; NaN components pass through (and restart the ramp from the state).
class VelocitySlew {
 public:
  explicit VelocitySlew(const PositionControlParams& p) : p_(p) {}
  // Returns the slewed setpoint; `acc_ff` gets the ramp's acceleration.
  Eigen::Vector3d update(const Eigen::Vector3d& target, const Eigen::Vector3d& velocity, double dt,
                         Eigen::Vector3d& acc_ff);
  void reset() { active_ = false; }

 private:
  PositionControlParams p_;
  Eigen::Vector3d current_ = Eigen::Vector3d::Zero();
  bool active_ = false;
};

class PositionControl {
 public:
  explicit PositionControl(const PositionControlParams& p);
  // position_sp components that are NaN are not controlled (their velocity is vel_ff alone, possibly NaN).
  // vel_ff NaN components count as zero where a position is given. xy_speed_limit <= xy_vel_max narrows
  // the horizontal limit (a commanded speed); the correction toward the position gets priority over
  // the feed-forward.
  Eigen::Vector3d update(const Eigen::Vector3d& position_sp, const Eigen::Vector3d& vel_ff,
                         const Eigen::Vector3d& position, double xy_speed_limit) const;
  const PositionControlParams& params() const { return p_; }

 private:
  PositionControlParams p_;
};

}  // namespace vdt::control
