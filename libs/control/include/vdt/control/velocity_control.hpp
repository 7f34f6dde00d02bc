#pragma once
// Multicopter velocity loop (PX4 mc_pos_control): PID on the velocity error to an acceleration setpoint,
// D on the measured (or differentiated) acceleration, tracking anti-windup horizontally, the vertical
// integrator frozen while the thrust is saturated in the direction of the error.
#include <Eigen/Core>

#include "vdt/control/param_table_fwd.hpp"
#include "vdt/control/thrust_control.hpp"

namespace vdt::control {

struct VelocityControlParams {
  double xy_p = 1.8, xy_i = 0.4, xy_d = 0.2;  // MPC_XY_VEL_P/I/D_ACC [1/s, 1/s^2, -]
  double z_p = 4.0, z_i = 2.0, z_d = 0.0;     // MPC_Z_VEL_P/I/D_ACC
  double derivative_cutoff_hz = 5.0;          // low-pass on the acceleration used by D
  double integral_max_mps2 = 4.0;             // |integral| per axis
  static const ParamSet<VelocityControlParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

class VelocityControl {
 public:
  explicit VelocityControl(const VelocityControlParams& p);

  // Acceleration setpoint (NED, m/s^2) for velocity_sp (NaN components: not controlled, acc_ff alone)
  // plus acc_ff (NaN = 0). measured_acc NaN: the velocity is differentiated.
  Eigen::Vector3d acceleration(const Eigen::Vector3d& velocity_sp, const Eigen::Vector3d& acc_ff,
                               const Eigen::Vector3d& velocity, const Eigen::Vector3d& measured_acc, double dt);
  // Integrates the last error with anti-windup, given what the thrust stage made of the setpoint.
  void integrate(const ThrustSetpoint& thrust, double dt);
  void reset(const Eigen::Vector3d& integral = Eigen::Vector3d::Zero());
  const Eigen::Vector3d& integral() const { return integral_; }
  const VelocityControlParams& params() const { return p_; }

 private:
  VelocityControlParams p_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_filtered_ = Eigen::Vector3d::Zero();
  bool has_last_ = false;
};

}  // namespace vdt::control
