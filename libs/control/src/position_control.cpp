#include "vdt/control/position_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/control_math.hpp"
#include "vdt/control/errors.hpp"

namespace vdt::control {

void PositionControlParams::validate() const {
  require_in("multicopter.position.xy_p", xy_p, 0.0, 20.0);
  require_in("multicopter.position.z_p", z_p, 0.0, 20.0);
  require_in("multicopter.position.xy_vel_max_mps", xy_vel_max, 0.1, 50.0);
  require_in("multicopter.position.z_vel_max_up_mps", z_vel_max_up, 0.1, 20.0);
  require_in("multicopter.position.z_vel_max_down_mps", z_vel_max_down, 0.1, 20.0);
  require_in("multicopter.position.acc_hor_max_mps2", acc_hor_max, 0.1, 50.0);
  require_in("multicopter.position.acc_up_max_mps2", acc_up_max, 0.1, 50.0);
  require_in("multicopter.position.acc_down_max_mps2", acc_down_max, 0.1, 50.0);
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
