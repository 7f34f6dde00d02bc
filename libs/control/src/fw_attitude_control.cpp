#include "vdt/control/fw_attitude_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/param_table.hpp"
#include "vdt/dynamics/quaternion.hpp"

namespace vdt::control {

const ParamSet<FwAttitudeParams>& FwAttitudeParams::table() {
  using P = FwAttitudeParams;
  using units::si;
  static const ParamSet<P> set{
      "fixed_wing.attitude",
      "Fixed-wing attitude loop: first-order roll and pitch tracking, coordinated-turn yaw rate.",
      {
          {"roll_time_constant_s", &P::roll_time_constant_s, si("s"), 0.05, 5.0, "FW_R_TC"},
          {"pitch_time_constant_s", &P::pitch_time_constant_s, si("s"), 0.05, 5.0, "FW_P_TC"},
          {"roll_rate_max_deg_s", &P::roll_rate_max, units::kDegPerS, 0.0, 1000.0, "body roll-rate limit"},
          {"pitch_rate_max_deg_s", &P::pitch_rate_max, units::kDegPerS, 0.0, 1000.0, "body pitch-rate limit"},
          {"yaw_rate_max_deg_s", &P::yaw_rate_max, units::kDegPerS, 0.0, 1000.0, "body yaw-rate limit"},
      }};
  return set;
}

void FwAttitudeParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

FwAttitudeControl::FwAttitudeControl(const FwAttitudeParams& p) : p_(p) { p_.validate(); }

Eigen::Vector3d FwAttitudeControl::update(const Eigen::Quaterniond& q, double roll_sp, double pitch_sp,
                                          double airspeed) const {
  const Eigen::Vector3d e = dynamics::euler_from_quaternion(q);
  const double phi = e.x(), theta = e.y();
  const double phi_dot = (roll_sp - phi) / p_.roll_time_constant_s;
  const double theta_dot = (pitch_sp - theta) / p_.pitch_time_constant_s;
  // Coordinated turn: the heading rate that the bank angle sustains without sideslip.
  const double psi_dot = 9.80665 * std::tan(std::clamp(phi, -1.2, 1.2)) / std::max(airspeed, 5.0);
  Eigen::Vector3d rate(phi_dot - std::sin(theta) * psi_dot,
                       std::cos(phi) * theta_dot + std::sin(phi) * std::cos(theta) * psi_dot,
                       -std::sin(phi) * theta_dot + std::cos(phi) * std::cos(theta) * psi_dot);
  rate.x() = std::clamp(rate.x(), -p_.roll_rate_max, p_.roll_rate_max);
  rate.y() = std::clamp(rate.y(), -p_.pitch_rate_max, p_.pitch_rate_max);
  rate.z() = std::clamp(rate.z(), -p_.yaw_rate_max, p_.yaw_rate_max);
  return rate;
}

}  // namespace vdt::control
