#include "vdt/control/velocity_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/control_math.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

const ParamSet<VelocityControlParams>& VelocityControlParams::table() {
  using P = VelocityControlParams;
  using units::si;
  static const ParamSet<P> set{
      "multicopter.velocity",
      "Velocity loop: PID on the velocity error to an acceleration setpoint (D on the measured "
      "acceleration).",
      {
          {"xy_p", &P::xy_p, si("1/s"), 0.0, 20.0, "MPC_XY_VEL_P_ACC: horizontal P"},
          {"xy_i", &P::xy_i, si("1/s^2"), 0.0, 20.0, "MPC_XY_VEL_I_ACC: horizontal I"},
          {"xy_d", &P::xy_d, si("-"), 0.0, 5.0, "MPC_XY_VEL_D_ACC: horizontal D"},
          {"z_p", &P::z_p, si("1/s"), 0.0, 30.0, "MPC_Z_VEL_P_ACC: vertical P"},
          {"z_i", &P::z_i, si("1/s^2"), 0.0, 30.0, "MPC_Z_VEL_I_ACC: vertical I"},
          {"z_d", &P::z_d, si("-"), 0.0, 5.0, "MPC_Z_VEL_D_ACC: vertical D"},
          {"derivative_cutoff_hz", &P::derivative_cutoff_hz, si("Hz"), 0.0, 100.0,
           "low-pass on the acceleration used by D"},
          {"integral_max_mps2", &P::integral_max_mps2, si("m/s^2"), 0.0, 20.0,
           "limit of |integral| per axis"},
      }};
  return set;
}

void VelocityControlParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

VelocityControl::VelocityControl(const VelocityControlParams& p) : p_(p) { p_.validate(); }

void VelocityControl::reset(const Eigen::Vector3d& integral) {
  integral_ = integral;
  error_.setZero();
  has_last_ = false;
  acc_filtered_.setZero();
}

Eigen::Vector3d VelocityControl::acceleration(const Eigen::Vector3d& velocity_sp, const Eigen::Vector3d& acc_ff,
                                              const Eigen::Vector3d& velocity,
                                              const Eigen::Vector3d& measured_acc, double dt) {
  Eigen::Vector3d acc_raw = measured_acc;
  if (!measured_acc.allFinite()) {
    acc_raw = has_last_ && dt > 0.0 ? Eigen::Vector3d((velocity - last_velocity_) / dt) : Eigen::Vector3d::Zero();
  }
  last_velocity_ = velocity;
  const double a = has_last_ ? lowpass_alpha(dt, p_.derivative_cutoff_hz) : 1.0;
  acc_filtered_ += a * (acc_raw - acc_filtered_);
  has_last_ = true;

  const Eigen::Vector3d kp(p_.xy_p, p_.xy_p, p_.z_p);
  const Eigen::Vector3d kd(p_.xy_d, p_.xy_d, p_.z_d);
  for (int i = 0; i < 3; ++i) {
    const double ff = std::isfinite(acc_ff[i]) ? acc_ff[i] : 0.0;
    if (std::isfinite(velocity_sp[i])) {
      error_[i] = velocity_sp[i] - velocity[i];
      acc_sp_[i] = kp[i] * error_[i] + integral_[i] - kd[i] * acc_filtered_[i] + ff;
    } else {
      error_[i] = 0.0;  // not controlled: keep the integral as it is
      acc_sp_[i] = ff;
    }
  }
  return acc_sp_;
}

void VelocityControl::integrate(const ThrustSetpoint& thrust, double dt) {
  Eigen::Vector3d e = error_;
  // Vertical: freeze while the thrust is at the limit that the error pushes against (NED: e_z > 0 wants less
  // thrust up).
  if ((thrust.z_at_min && e.z() >= 0.0) || (thrust.z_at_max && e.z() <= 0.0)) e.z() = 0.0;
  // Horizontal: tracking anti-windup, the integrator unwinds by the part of the demand the tilt could not make.
  if (p_.xy_p > 0.0) {
    const Eigen::Vector2d demanded = acc_sp_.head<2>();
    const Eigen::Vector2d limited =
        demanded.squaredNorm() > thrust.acc_xy_produced.squaredNorm() ? thrust.acc_xy_produced : demanded;
    e.head<2>() -= (2.0 / p_.xy_p) * (demanded - limited);
  }
  const Eigen::Vector3d ki(p_.xy_i, p_.xy_i, p_.z_i);
  integral_ += e.cwiseProduct(ki) * dt;
  integral_ = integral_.cwiseMax(-p_.integral_max_mps2).cwiseMin(p_.integral_max_mps2);
}

}  // namespace vdt::control
