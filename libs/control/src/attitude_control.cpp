#include "vdt/control/attitude_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/errors.hpp"

namespace vdt::control {

void AttitudeControlParams::validate() const {
  require_in("multicopter.attitude.roll_p", roll_p, 0.0, 30.0);
  require_in("multicopter.attitude.pitch_p", pitch_p, 0.0, 30.0);
  require_in("multicopter.attitude.yaw_p", yaw_p, 0.0, 30.0);
  require_in("multicopter.attitude.yaw_weight", yaw_weight, 0.0, 1.0);
  require_in("multicopter.attitude.roll_rate_max_deg_s", roll_rate_max, 0.0, 20.0);
  require_in("multicopter.attitude.pitch_rate_max_deg_s", pitch_rate_max, 0.0, 20.0);
  require_in("multicopter.attitude.yaw_rate_max_deg_s", yaw_rate_max, 0.0, 20.0);
}

AttitudeControl::AttitudeControl(const AttitudeControlParams& p) : p_(p) { p_.validate(); }

Eigen::Vector3d AttitudeControl::update(const Eigen::Quaterniond& q_in, const Eigen::Quaterniond& qd_in,
                                        double yaw_rate_ff) const {
  const Eigen::Quaterniond q = q_in.normalized();
  Eigen::Quaterniond qd = qd_in.normalized();
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = qd * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond qd_red = Eigen::Quaterniond::FromTwoVectors(e_z, e_z_d);
  if (std::fabs(qd_red.x()) > 1.0 - 1e-5 || std::fabs(qd_red.y()) > 1.0 - 1e-5) {
    qd_red = qd;  // thrust axes opposite: the full attitude is the only sensible target
  } else {
    qd_red = qd_red * q;
  }
  // Yaw part of the full setpoint relative to the reduced one, scaled by the yaw weight.
  Eigen::Quaterniond q_mix = qd_red.conjugate() * qd;
  if (q_mix.w() < 0.0) q_mix.coeffs() = -q_mix.coeffs();
  const double w = p_.yaw_weight;
  const double q0 = std::clamp(q_mix.w(), -1.0, 1.0);
  const double q3 = std::clamp(q_mix.z(), -1.0, 1.0);
  qd = qd_red * Eigen::Quaterniond(std::cos(w * std::acos(q0)), 0.0, 0.0, std::sin(w * std::asin(q3)));

  Eigen::Quaterniond qe = q.conjugate() * qd;
  if (qe.w() < 0.0) qe.coeffs() = -qe.coeffs();
  const Eigen::Vector3d eq = 2.0 * qe.vec();
  // The yaw gain is divided by the weight so that the weight shapes the mix, not the yaw bandwidth.
  const double yaw_gain = w > 1e-4 ? p_.yaw_p / w : 0.0;
  Eigen::Vector3d rate = eq.cwiseProduct(Eigen::Vector3d(p_.roll_p, p_.pitch_p, yaw_gain));
  rate += q.conjugate() * Eigen::Vector3d(0.0, 0.0, yaw_rate_ff);
  rate.x() = std::clamp(rate.x(), -p_.roll_rate_max, p_.roll_rate_max);
  rate.y() = std::clamp(rate.y(), -p_.pitch_rate_max, p_.pitch_rate_max);
  rate.z() = std::clamp(rate.z(), -p_.yaw_rate_max, p_.yaw_rate_max);
  return rate;
}

}  // namespace vdt::control
