#pragma once

#include <Eigen/Core>

#include "vdt/aero/aerodb.hpp"
#include "vdt/aero/schema.hpp"

// From the air-relative velocity to the query, and from coefficients to body-axis forces and moments.
namespace vdt::aero {

struct AirData {
  double airspeed_mps = 0.0;
  double alpha_rad = 0.0;  // atan2(w, u): the full circle (-pi, pi], so hover and backward flight are covered
  double beta_rad = 0.0;   // asin(v / V): [-pi/2, pi/2]
};

// velocity_body_mps: velocity of the vehicle relative to the air mass, body FRD axes. At zero airspeed the
// angles are undefined and are returned as zero (the dynamic pressure is then zero as well, so no load
// depends on them).
AirData air_data(const Eigen::Vector3d& velocity_body_mps) noexcept;

struct NondimensionalRates {
  double p_hat = 0.0;  // b p / (2V)
  double q_hat = 0.0;  // c q / (2V)
  double r_hat = 0.0;  // b r / (2V)
};

// Below kMinAirspeedForRates the rates are returned as zero: the dimensional damping load is proportional to
// qbar * rate_hat = rho V b p / 4, which vanishes with V, so dropping it there changes no load measurably.
inline constexpr double kMinAirspeedForRates = 1e-6;
NondimensionalRates nondimensional_rates(const Eigen::Vector3d& omega_body_radps, double airspeed_mps,
                                         const ReferenceGeometry& reference) noexcept;

// Columns are the wind axes (x along the relative velocity, z in the body symmetry plane) in body FRD
// components, so it maps wind-axis components to body-axis components.
Eigen::Matrix3d wind_to_body(double alpha_rad, double beta_rad) noexcept;
// The same matrix from the air velocity itself, without trigonometry: cos alpha = u / |(u, w)|,
// sin alpha = w / |(u, w)|, cos beta = |(u, w)| / V, sin beta = v / V. Equals wind_to_body(air_data(v)) to
// rounding (identity at zero airspeed, alpha = 0 when u = w = 0, as air_data gives).
Eigen::Matrix3d wind_to_body(const Eigen::Vector3d& velocity_body_mps) noexcept;

struct BodyLoads {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();    // body FRD
  Eigen::Vector3d moment_Nm = Eigen::Vector3d::Zero();  // body FRD, about `reference_point_m`
  Eigen::Vector3d reference_point_m = Eigen::Vector3d::Zero();
};

// F_body = qbar S R_wb(alpha, beta) [-CD, CY, -CL];  M_body = qbar S [b Cl, c Cm, b Cn], about the database's
// moment reference point.
BodyLoads body_loads(const Coefficients& c, double alpha_rad, double beta_rad, double dynamic_pressure_Pa,
                     const ReferenceGeometry& reference) noexcept;

// The same with the wind-to-body matrix given (e.g. from wind_to_body(velocity), computed once per
// evaluation).
BodyLoads body_loads(const Coefficients& c, const Eigen::Matrix3d& wind_to_body_matrix,
                     double dynamic_pressure_Pa, const ReferenceGeometry& reference) noexcept;

// The same loads with the moment taken about another point (body FRD, same origin as the reference point).
BodyLoads about_point(const BodyLoads& loads, const Eigen::Vector3d& point_m) noexcept;

// Builds the query for a state: airspeed, body rates, Mach number and control deflections in one place.
AeroQuery make_query(const AirData& air, double mach, const NondimensionalRates& rates, double delta_e_rad,
                     double delta_a_rad, double delta_r_rad) noexcept;

}  // namespace vdt::aero
