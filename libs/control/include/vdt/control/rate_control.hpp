#pragma once
// Body-rate PID (PX4 mc_rate_control / fw_rate_control RateControl): normalised torque
// = P e + I + D (on the filtered angular acceleration) + FF * rate_sp, integrator limited and frozen in the
// direction the allocator reports saturated. Normalised torque 1 = torque_scale_nm on that axis.
#include <Eigen/Core>
#include <array>
#include <string>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct AxisGains {
  double p = 0.0, i = 0.0, d = 0.0, ff = 0.0;
  double integral_limit = 0.3;
  static const ParamSet<AxisGains>& table();
};

struct RateControlParams {
  AxisGains roll{}, pitch{}, yaw{};
  Eigen::Vector3d torque_scale_nm = Eigen::Vector3d::Ones();
  double derivative_cutoff_hz = 30.0;
  static const ParamSet<RateControlParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate(const std::string& prefix) const;
};

struct AxisSaturation {
  std::array<bool, 3> positive{};  // more torque on this axis was asked than the actuators could give
  std::array<bool, 3> negative{};
};

class RateControl {
 public:
  explicit RateControl(const RateControlParams& p, const std::string& prefix = "rate");
  // Normalised torque for the rate setpoint; `saturation` is the allocator's report of the last cycle.
  Eigen::Vector3d update(const Eigen::Vector3d& rate_sp, const Eigen::Vector3d& rate, double dt,
                         const AxisSaturation& saturation, bool integrate = true);
  void reset();
  Eigen::Vector3d torque_nm(const Eigen::Vector3d& normalised) const {
    return normalised.cwiseProduct(p_.torque_scale_nm);
  }
  const Eigen::Vector3d& integral() const { return integral_; }
  const RateControlParams& params() const { return p_; }

 private:
  RateControlParams p_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_dot_ = Eigen::Vector3d::Zero();
  bool has_last_ = false;
};

}  // namespace vdt::control
