#include "vdt/aero/body_loads.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace vdt::aero {

AirData air_data(const Eigen::Vector3d& v) noexcept {
  AirData out;
  out.airspeed_mps = v.norm();
  if (!(out.airspeed_mps > 0.0)) return out;
  out.alpha_rad = std::atan2(v.z(), v.x());
  // Rounding can push |v|/V a hair past 1.
  out.beta_rad = std::asin(std::clamp(v.y() / out.airspeed_mps, -1.0, 1.0));
  return out;
}

NondimensionalRates nondimensional_rates(const Eigen::Vector3d& omega, double airspeed,
                                         const ReferenceGeometry& ref) noexcept {
  NondimensionalRates out;
  if (!(airspeed > kMinAirspeedForRates)) return out;
  const double k = 1.0 / (2.0 * airspeed);
  out.p_hat = ref.span_m * omega.x() * k;
  out.q_hat = ref.chord_m * omega.y() * k;
  out.r_hat = ref.span_m * omega.z() * k;
  return out;
}

Eigen::Matrix3d wind_to_body(double alpha, double beta) noexcept {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double cb = std::cos(beta), sb = std::sin(beta);
  Eigen::Matrix3d r;
  r << ca * cb, -ca * sb, -sa,  //
      sb, cb, 0.0,              //
      sa * cb, -sa * sb, ca;
  return r;
}

Eigen::Matrix3d wind_to_body(const Eigen::Vector3d& v) noexcept {
  const double speed = v.norm();
  if (!(speed > 0.0)) return Eigen::Matrix3d::Identity();
  const double in_plane = std::sqrt(v.x() * v.x() + v.z() * v.z());
  double ca = 1.0, sa = 0.0;
  if (in_plane > 0.0) {
    ca = v.x() / in_plane;
    sa = v.z() / in_plane;
  }
  const double cb = in_plane / speed, sb = std::clamp(v.y() / speed, -1.0, 1.0);
  Eigen::Matrix3d r;
  r << ca * cb, -ca * sb, -sa,  //
      sb, cb, 0.0,              //
      sa * cb, -sa * sb, ca;
  return r;
}

BodyLoads body_loads(const Coefficients& c, double alpha, double beta, double qbar,
                     const ReferenceGeometry& ref) noexcept {
  return body_loads(c, wind_to_body(alpha, beta), qbar, ref);
}

BodyLoads body_loads(const Coefficients& c, const Eigen::Matrix3d& r_wb, double qbar,
                     const ReferenceGeometry& ref) noexcept {
  BodyLoads out;
  const double qs = qbar * ref.area_m2;
  out.force_N = qs * (r_wb * Eigen::Vector3d(-c.CD, c.CY, -c.CL));
  out.moment_Nm = qs * Eigen::Vector3d(ref.span_m * c.Cl, ref.chord_m * c.Cm, ref.span_m * c.Cn);
  out.reference_point_m = ref.moment_reference_point_m;
  return out;
}

BodyLoads about_point(const BodyLoads& loads, const Eigen::Vector3d& point) noexcept {
  BodyLoads out = loads;
  // M_P = M_R + (r_R - r_P) x F
  out.moment_Nm = loads.moment_Nm + (loads.reference_point_m - point).cross(loads.force_N);
  out.reference_point_m = point;
  return out;
}

AeroQuery make_query(const AirData& air, double mach, const NondimensionalRates& rates, double delta_e,
                     double delta_a, double delta_r) noexcept {
  AeroQuery q;
  q.alpha = air.alpha_rad;
  q.beta = air.beta_rad;
  q.mach = mach;
  q.p_hat = rates.p_hat;
  q.q_hat = rates.q_hat;
  q.r_hat = rates.r_hat;
  q.delta_e = delta_e;
  q.delta_a = delta_a;
  q.delta_r = delta_r;
  return q;
}

}  // namespace vdt::aero
