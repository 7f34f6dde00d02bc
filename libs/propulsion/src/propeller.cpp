#include "vdt/propulsion/propeller.hpp"

#include <cmath>
#include <numbers>

#include "validation.hpp"

namespace vdt::propulsion {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double zeroThrustInflow(const PropellerParams& p) {
  p.validate();
  return p.zero_thrust_advance_ratio * (p.reference_speed_rpm / 60.0) * p.diameter_m;
}

}  // namespace

void PropellerParams::validate() const {
  detail::requirePositive("propeller.diameter_m", diameter_m);
  detail::requirePositive("propeller.reference_speed_rpm", reference_speed_rpm);
  detail::requirePositive("propeller.reference_density_kgm3", reference_density_kgm3);
  detail::requirePositive("propeller.zero_thrust_advance_ratio", zero_thrust_advance_ratio);
  detail::requirePositive("propeller.static_ct_over_cp", static_ct_over_cp);
  detail::requireInRange("propeller.profile_power_fraction", profile_power_fraction, 0.0, 1.0,
                         "must lie in [0, 1]");
  detail::requireNonNegative("propeller.rotor_inertia_kgm2", rotor_inertia_kgm2);
  const double v0 = zero_thrust_advance_ratio * (reference_speed_rpm / 60.0) * diameter_m;
  if (!thrust_table.inflow_mps.empty() && !(v0 > thrust_table.inflow_mps.back())) {
    throw ParameterError(
        "propeller.zero_thrust_advance_ratio", zero_thrust_advance_ratio,
        "puts zero thrust at " + std::to_string(v0) + " m/s, not beyond the last measured inflow");
  }
}

Propeller::Propeller(const PropellerParams& params)
    : params_(params),
      curve_(params.thrust_table, zeroThrustInflow(params)),
      omega_ref_(params.reference_speed_rpm * kTwoPi / 60.0) {
  const double n = params_.reference_speed_rpm / 60.0;
  const double d = params_.diameter_m;
  const double rho = params_.reference_density_kgm3;
  ct0_ = curve_.staticThrust() / (rho * n * n * std::pow(d, 4));
  cp0_ = ct0_ / params_.static_ct_over_cp;
  // Q = P / omega = CP rho n^3 D^5 / (2 pi n).
  torque_ref_ = cp0_ * rho * n * n * std::pow(d, 5) / kTwoPi;
}

PropellerLoads Propeller::loads(double omega, double inflow, double density) const {
  PropellerLoads out;
  if (!(omega > 0.0)) return out;
  const double s = omega / omega_ref_;
  const double n = omega / kTwoPi;
  out.advance_ratio = inflow / (n * params_.diameter_m);
  // Advance-ratio similarity: at speed ratio s the rotor sees the table's J when the table inflow
  // is inflow / s, and forces scale with s^2 (and with density).
  const double table_inflow = inflow / s;
  const double density_ratio = density / params_.reference_density_kgm3;
  const double thrust_ratio = curve_.thrust(table_inflow) / curve_.staticThrust();
  out.thrust_n = density_ratio * s * s * curve_.staticThrust() * thrust_ratio;
  const double fp = params_.profile_power_fraction;
  out.torque_nm = density_ratio * s * s * torque_ref_ * (fp + (1.0 - fp) * thrust_ratio);
  return out;
}

}  // namespace vdt::propulsion
