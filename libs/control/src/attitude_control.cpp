#include "vdt/control/attitude_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/param_table.hpp"

namespace vdt::control {

const ParamSet<AttitudeControlParams>& AttitudeControlParams::table() {
  using P = AttitudeControlParams;
  using units::si;
  static const ParamSet<P> set{
      "multicopter.attitude",
      "Attitude loop: thrust axis first, yaw blended in with a weight, body rates limited.",
      {
          {"roll_p", &P::roll_p, si("1/s"), 0.0, 30.0, "MC_ROLL_P"},
          {"pitch_p", &P::pitch_p, si("1/s"), 0.0, 30.0, "MC_PITCH_P"},
          {"yaw_p", &P::yaw_p, si("1/s"), 0.0, 30.0, "MC_YAW_P"},
          {"yaw_weight", &P::yaw_weight, si("-"), 0.0, 1.0,
           "MC_YAW_WEIGHT: share of yaw in the attitude error"},
          {"roll_rate_max_deg_s", &P::roll_rate_max, units::kDegPerS, 0.0, 1000.0, "MC_ROLLRATE_MAX"},
          {"pitch_rate_max_deg_s", &P::pitch_rate_max, units::kDegPerS, 0.0, 1000.0, "MC_PITCHRATE_MAX"},
          {"yaw_rate_max_deg_s", &P::yaw_rate_max, units::kDegPerS, 0.0, 1000.0, "MC_YAWRATE_MAX"},
      }};
  return set;
}

void AttitudeControlParams::validate() const {
  check_params(table(), *this, std::string(table().path));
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
