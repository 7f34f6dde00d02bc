#include "vdt/control/position_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/control_math.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

const ParamSet<PositionControlParams>& PositionControlParams::table() {
  using P = PositionControlParams;
  using units::si;
  static const ParamSet<P> set{
      "multicopter.position",
      "Position loop: P on the position error to a velocity setpoint, and the slew of that setpoint.",
      {
          {"xy_p", &P::xy_p, si("1/s"), 0.0, 20.0, "MPC_XY_P: horizontal position error to velocity"},
          {"z_p", &P::z_p, si("1/s"), 0.0, 20.0, "MPC_Z_P: vertical position error to velocity"},
          {"xy_vel_max_mps", &P::xy_vel_max, si("m/s"), 0.1, 50.0, "MPC_XY_VEL_MAX: horizontal speed limit"},
          {"z_vel_max_up_mps", &P::z_vel_max_up, si("m/s"), 0.1, 20.0, "MPC_Z_VEL_MAX_UP: climb speed limit"},
          {"z_vel_max_down_mps", &P::z_vel_max_down, si("m/s"), 0.1, 20.0,
           "MPC_Z_VEL_MAX_DN: descent speed limit"},
          {"acc_hor_max_mps2", &P::acc_hor_max, si("m/s^2"), 0.1, 50.0,
           "MPC_ACC_HOR: horizontal velocity setpoint slew (steps become ramps, their acceleration fed "
           "forward)"},
          {"acc_up_max_mps2", &P::acc_up_max, si("m/s^2"), 0.1, 50.0, "MPC_ACC_UP_MAX: upward setpoint slew"},
          {"acc_down_max_mps2", &P::acc_down_max, si("m/s^2"), 0.1, 50.0,
           "MPC_ACC_DOWN_MAX: downward setpoint slew"},
      }};
  return set;
}

void PositionControlParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

Eigen::Vector3d VelocitySlew::update(const Eigen::Vector3d& target, const Eigen::Vector3d& velocity, double dt,
                                     Eigen::Vector3d& acc_ff) {
  if (!active_) {
    current_ = velocity;
    active_ = true;
  }
  Eigen::Vector3d out = target;
  const Eigen::Vector3d before = current_;
  if (std::isfinite(target.x()) && std::isfinite(target.y())) {
    const Eigen::Vector2d step = target.head<2>() - current_.head<2>();
    const double max_step = p_.acc_hor_max * dt;
    current_.head<2>() += step.norm() > max_step ? Eigen::Vector2d(step.normalized() * max_step) : step;
    out.head<2>() = current_.head<2>();
  } else {
    current_.head<2>() = velocity.head<2>();
  }
  if (std::isfinite(target.z())) {
    current_.z() += std::clamp(target.z() - current_.z(), -p_.acc_up_max * dt, p_.acc_down_max * dt);
    out.z() = current_.z();
  } else {
    current_.z() = velocity.z();
  }
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(target[i]) && !std::isfinite(acc_ff[i])) acc_ff[i] = (current_[i] - before[i]) / dt;
  }
  return out;
}

PositionControl::PositionControl(const PositionControlParams& p) : p_(p) { p_.validate(); }

Eigen::Vector3d PositionControl::update(const Eigen::Vector3d& position_sp, const Eigen::Vector3d& vel_ff,
                                        const Eigen::Vector3d& position, double xy_speed_limit) const {
  const Eigen::Vector3d gains(p_.xy_p, p_.xy_p, p_.z_p);
  Eigen::Vector3d from_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(position_sp[i])) {
      from_position[i] = gains[i] * (position_sp[i] - position[i]);
      out[i] = from_position[i] + (std::isfinite(vel_ff[i]) ? vel_ff[i] : 0.0);
    } else {
      out[i] = vel_ff[i];  // NaN stays NaN: velocity not controlled on this axis
    }
  }
  const double limit = std::clamp(std::isfinite(xy_speed_limit) ? xy_speed_limit : p_.xy_vel_max, 0.0,
                                  p_.xy_vel_max);
  if (std::isfinite(out.x()) && std::isfinite(out.y())) {
    const Eigen::Vector2d xy = constrain_xy(from_position.head<2>(), out.head<2>() - from_position.head<2>(),
                                            limit);
    out.head<2>() = xy;
  }
  if (std::isfinite(out.z())) out.z() = std::clamp(out.z(), -p_.z_vel_max_up, p_.z_vel_max_down);
  return out;
}

}  // namespace vdt::control
