#include "vdt/dynamics/printed_equations.hpp"

#include <cmath>

namespace vdt::dynamics::printed {

Rates seed_equations(const Inputs& in) {
  const double u = in.velocity_body(0), v = in.velocity_body(1), w = in.velocity_body(2);
  const double p = in.rate_body(0), q = in.rate_body(1), r = in.rate_body(2);
  const double fx = in.force_body(0), fy = in.force_body(1), fz = in.force_body(2);
  const double l = in.moment_body(0), m = in.moment_body(1), n = in.moment_body(2);
  const double ixx = in.ixx, iyy = in.iyy, izz = in.izz, ixz = in.ixz;
  const double g = in.g, mass = in.mass;

  Rates out;
  out.velocity_dot(0) = r * v - q * w - g * std::sin(in.theta) + fx / mass;
  out.velocity_dot(1) = p * w - u * r + g * std::sin(in.phi) * std::cos(in.theta) + fy / mass;
  out.velocity_dot(2) = q * u + p * v + g * std::cos(in.phi) * std::cos(in.theta) + fz / mass;

  const double k = izz * ixx / (izz * ixx - ixz * ixz);
  out.rate_dot(0) =
      k * ((izz - iyy) / ixx * q * r + (izz - iyy) / ixx * (ixz / ixx) * p * q -
           ixz * ixz / (izz * ixx) * q * r + ixz / (izz * ixx) * n + ixz / ixx * p * q + l / ixx);
  out.rate_dot(1) = (izz - ixx) / iyy * p * r + (r * r - p * p) * ixz / iyy + m / iyy;
  out.rate_dot(2) =
      k * ((ixx - iyy) / izz * p * q + (iyy - izz) / ixx * (ixz / izz) * q * r +
           ixz * ixz / (izz * ixx) * p * q + ixz / (izz * ixx) * l - ixz / izz * q * r + n / izz);
  return out;
}

}  // namespace vdt::dynamics::printed
