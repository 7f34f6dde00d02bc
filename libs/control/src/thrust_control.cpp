#include "vdt/control/thrust_control.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/control_math.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

namespace {
constexpr double kG = 9.80665;
}

const ParamSet<ThrustControlParams>& ThrustControlParams::table() {
  using P = ThrustControlParams;
  using units::si;
  static const ParamSet<P> set{
      "multicopter.thrust",
      "Acceleration setpoint to a normalised thrust vector (1 = the static thrust of the four rotors) and an "
      "attitude.",
      {
          {"hover_thrust", &P::hover_thrust, si("-"), 0.05, 0.9,
           "MPC_THR_HOVER: collective that holds the weight"},
          {"thrust_min", &P::thrust_min, si("-"), 0.0, 1.0, "MPC_THR_MIN: lowest collective"},
          {"thrust_max", &P::thrust_max, si("-"), 0.0, 1.0, "MPC_THR_MAX: highest collective"},
          {"tilt_max_deg", &P::tilt_max_rad, units::kDeg, 0.0, 85.0,
           "MPC_TILTMAX_AIR: largest tilt of the thrust"},
          {"xy_thrust_margin", &P::xy_thrust_margin, si("-"), 0.0, 0.5,
           "MPC_THR_XY_MARG: horizontal thrust kept even at vertical saturation"},
      },
      {},
      {{"thrust_min", Relation::kAtMost, "hover_thrust"},
       {"thrust_max", Relation::kAtLeast, "hover_thrust"}}};
  return set;
}

void ThrustControlParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

ThrustControl::ThrustControl(const ThrustControlParams& p) : p_(p) { p_.validate(); }

ThrustSetpoint ThrustControl::thrust(const Eigen::Vector3d& acc) const {
  ThrustSetpoint out;
  Eigen::Vector3d body_z = Eigen::Vector3d(-acc.x(), -acc.y(), kG).normalized();
  body_z = limit_tilt(body_z, Eigen::Vector3d::UnitZ(), p_.tilt_max_rad);
  // Collective from the vertical demand only (PX4): horizontal acceleration follows from the tilt.
  double collective_z = (kG - acc.z()) * (p_.hover_thrust / kG);  // vertical thrust component (up > 0)
  double collective = collective_z / body_z.z();
  if (collective <= p_.thrust_min) {
    collective = p_.thrust_min;
    out.z_at_min = true;
  }
  Eigen::Vector3d thr = -body_z * collective;
  // Vertical priority with a horizontal margin (PX4 _velocityControl).
  const double thr_max = p_.thrust_max;
  const double margin = std::min(p_.xy_thrust_margin, thr_max * std::sin(p_.tilt_max_rad));
  const double z_max = std::sqrt(std::max(0.0, thr_max * thr_max - margin * margin));
  if (-thr.z() > z_max) {
    thr.z() = -z_max;
    out.z_at_max = true;
  }
  const double xy_max = std::sqrt(std::max(0.0, thr_max * thr_max - thr.z() * thr.z()));
  const double xy = thr.head<2>().norm();
  if (xy > xy_max) thr.head<2>() *= xy_max / xy;
  out.thrust_ned = thr;
  out.collective = thr.norm();
  out.acc_xy_produced = thr.head<2>() * (kG / p_.hover_thrust);
  return out;
}

Eigen::Quaterniond ThrustControl::attitude(const Eigen::Vector3d& thrust_ned, double yaw) {
  const Eigen::Vector3d body_z =
      thrust_ned.squaredNorm() > 1e-12 ? Eigen::Vector3d(-thrust_ned.normalized()) : Eigen::Vector3d::UnitZ();
  return bodyz_to_attitude(body_z, yaw);
}

}  // namespace vdt::control
