#include "vdt/aero/gen/handbook.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace vdt::aero::gen {
namespace {

double compressibility(double mach) {
  if (!(mach >= 0.0 && mach < 0.7)) {
    // Prandtl-Glauert is a subsonic linear correction; past ~0.7 it is not a handbook estimate any more.
    throw std::invalid_argument("handbook: Mach " + std::to_string(mach) + " outside [0, 0.7)");
  }
  return std::sqrt(1.0 - mach * mach);
}

}  // namespace

double helmbold_lift_slope(double a, double kappa, double mach) {
  const double b = compressibility(mach);
  return 2.0 * std::numbers::pi * a / (2.0 + std::sqrt(a * a * b * b / (kappa * kappa) + 4.0));
}

double helmbold_antisymmetric_lift_slope(double a, double kappa, double mach) {
  const double b = compressibility(mach);
  return 2.0 * std::numbers::pi * a / (4.0 + std::sqrt(a * a * b * b / (kappa * kappa) + 16.0));
}

double prandtl_box_wing_factor(double gap_over_span) {
  return (1.0 + 0.45 * gap_over_span) / (1.04 + 2.81 * gap_over_span);
}

double raymer_oswald_straight_wing(double a) {
  return 1.78 * (1.0 - 0.045 * std::pow(a, 0.68)) - 0.64;
}

double flap_effectiveness(double cf_c) {
  const double theta = std::acos(2.0 * cf_c - 1.0);
  return 1.0 - (theta - std::sin(theta)) / std::numbers::pi;
}

double viterna_cd_max(double a) {
  return 1.11 + 0.018 * a;
}

double turbulent_skin_friction(double re) {
  return 0.455 / std::pow(std::log10(re), 2.58);
}

double fuselage_form_factor(double f) {
  return 1.0 + 60.0 / (f * f * f) + f / 400.0;
}

double logistic(double x) {
  return 1.0 / (1.0 + std::exp(-x));
}

double attached_weight(double angle, double lower, double upper, double sharpness) {
  return logistic(sharpness * (upper - angle)) * logistic(sharpness * (angle - lower));
}

double wrap_pi(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  double w = std::fmod(angle + std::numbers::pi, two_pi);
  if (w < 0.0) w += two_pi;
  return w - std::numbers::pi;
}

}  // namespace vdt::aero::gen
