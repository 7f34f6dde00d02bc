#include "vdt/dynamics/dryden.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {
namespace {

constexpr double kFoot = 0.3048;

// One step of the normalised second-order Dryden state z (unit stationary covariance) with
// beta = V dt / L. In these coordinates the transition is e^-beta [[1+beta, beta], [-beta, 1-beta]]
// and the process-noise covariance is I - Phi Phi^T, which is exact for any step length.
void step_second_order(Eigen::Vector2d& z, double beta, double n1, double n2) {
  const double e = std::exp(-beta);
  Eigen::Matrix2d phi;
  phi << e * (1.0 + beta), e * beta, -e * beta, e * (1.0 - beta);
  const Eigen::Matrix2d q = Eigen::Matrix2d::Identity() - phi * phi.transpose();
  const double l11 = std::sqrt(std::max(q(0, 0), 0.0));
  const double l21 = l11 > 0.0 ? q(1, 0) / l11 : 0.0;
  const double l22 = std::sqrt(std::max(q(1, 1) - l21 * l21, 0.0));
  z = phi * z + Eigen::Vector2d(l11 * n1, l21 * n1 + l22 * n2);
}

// y = sigma/2 (z1 + sqrt(3) z2) realises (1 + sqrt(3) T s) / (1 + T s)^2 with variance sigma^2.
double second_order_output(const Eigen::Vector2d& z, double sigma) {
  return 0.5 * sigma * (z(0) + std::numbers::sqrt3 * z(1));
}

}  // namespace

DrydenScales dryden_low_altitude_scales(double altitude_agl, double wind_speed_20ft) {
  require(std::isfinite(altitude_agl), "dryden_low_altitude_scales", "altitude_agl [m]", altitude_agl,
          "must be finite");
  require(std::isfinite(wind_speed_20ft) && wind_speed_20ft >= 0.0, "dryden_low_altitude_scales",
          "wind_speed_20ft [m/s]", wind_speed_20ft, "must be finite and >= 0");
  const double h_ft = std::clamp(altitude_agl / kFoot, 10.0, 1000.0);
  const double base = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  s.length_w = h_ft * kFoot;
  s.length_u = h_ft / std::pow(base, 1.2) * kFoot;
  s.length_v = s.length_u;
  s.sigma_w = 0.1 * wind_speed_20ft;
  s.sigma_u = s.sigma_w / std::pow(base, 0.4);
  s.sigma_v = s.sigma_u;
  return s;
}

DrydenTurbulence::DrydenTurbulence(DrydenOptions options) : options_(options) {
  require(std::isfinite(options_.wind_speed_20ft) && options_.wind_speed_20ft >= 0.0, "DrydenTurbulence",
          "wind_speed_20ft [m/s]", options_.wind_speed_20ft, "must be finite and >= 0");
  require(std::isfinite(options_.wingspan) && options_.wingspan >= 0.0, "DrydenTurbulence", "wingspan [m]",
          options_.wingspan, "must be finite and >= 0");
  require(std::isfinite(options_.min_airspeed) && options_.min_airspeed > 0.0, "DrydenTurbulence",
          "min_airspeed [m/s]", options_.min_airspeed, "must be finite and > 0");
  reset(options_.seed);
}

void DrydenTurbulence::reset(std::uint32_t seed) {
  options_.seed = seed;
  rng_.seed(seed);
  normal_.reset();
  // Normalised states start in their stationary distribution, so there is no start-up transient.
  xu_ = normal_(rng_);
  xv_ = Eigen::Vector2d(normal_(rng_), normal_(rng_));
  xw_ = Eigen::Vector2d(normal_(rng_), normal_(rng_));
  xp_ = normal_(rng_);
  lowpass_primed_ = false;
  rate_q_ = rate_r_ = 0.0;
  scales_ = DrydenScales{};
}

void DrydenTurbulence::step(double dt, double altitude_agl, double airspeed) {
  require(std::isfinite(dt) && dt > 0.0, "DrydenTurbulence::step", "dt [s]", dt, "must be finite and > 0");
  require(std::isfinite(airspeed), "DrydenTurbulence::step", "airspeed [m/s]", airspeed, "must be finite");
  scales_ = dryden_low_altitude_scales(altitude_agl, options_.wind_speed_20ft);
  const double v = std::max(std::abs(airspeed), options_.min_airspeed);

  const double a_u = std::exp(-v * dt / scales_.length_u);
  xu_ = a_u * xu_ + std::sqrt(1.0 - a_u * a_u) * normal_(rng_);
  const double nv1 = normal_(rng_), nv2 = normal_(rng_);
  step_second_order(xv_, v * dt / scales_.length_v, nv1, nv2);
  const double nw1 = normal_(rng_), nw2 = normal_(rng_);
  step_second_order(xw_, v * dt / scales_.length_w, nw1, nw2);

  const double b = options_.wingspan;
  const double np = normal_(rng_);  // drawn even without rates so the velocity sequence is the same
  if (b <= 0.0) return;
  const double pi = std::numbers::pi;
  // p_g: H = sigma_w sqrt(0.8/V) (pi/(4b))^(1/6) / (L_w^(1/3) (1 + T s)), T = 4b/(pi V); with the
  // one-sided unit-PSD input of the MIL forms its variance is K^2 pi / (2 T).
  const double t_p = 4.0 * b / (pi * v);
  const double k_p = scales_.sigma_w * std::sqrt(0.8 / v) * std::pow(pi / (4.0 * b), 1.0 / 6.0) /
                     std::cbrt(scales_.length_w);
  sigma_p_ = k_p * std::sqrt(pi / (2.0 * t_p));
  const double a_p = std::exp(-dt / t_p);
  xp_ = a_p * xp_ + std::sqrt(1.0 - a_p * a_p) * np;

  // (s/V)/(1 + T s) x = (x - lowpass(x)) / (V T).
  const Eigen::Vector3d vel = velocity();
  if (!lowpass_primed_) {
    lowpass_q_ = vel(2);
    lowpass_r_ = vel(1);
    lowpass_primed_ = true;
  }
  const double t_q = 4.0 * b / (pi * v);
  const double t_r = 3.0 * b / (pi * v);
  lowpass_q_ += (1.0 - std::exp(-dt / t_q)) * (vel(2) - lowpass_q_);
  lowpass_r_ += (1.0 - std::exp(-dt / t_r)) * (vel(1) - lowpass_r_);
  rate_q_ = (vel(2) - lowpass_q_) / (v * t_q);
  rate_r_ = -(vel(1) - lowpass_r_) / (v * t_r);
}

Eigen::Vector3d DrydenTurbulence::velocity() const {
  return {scales_.sigma_u * xu_, second_order_output(xv_, scales_.sigma_v),
          second_order_output(xw_, scales_.sigma_w)};
}

Eigen::Vector3d DrydenTurbulence::velocity_ned(double axis_heading) const {
  const Eigen::Vector3d g = velocity();
  const double c = std::cos(axis_heading), s = std::sin(axis_heading);
  return {c * g(0) - s * g(1), s * g(0) + c * g(1), g(2)};
}

Eigen::Vector3d DrydenTurbulence::angular_rate() const {
  if (options_.wingspan <= 0.0) return Eigen::Vector3d::Zero();
  return {sigma_p_ * xp_, rate_q_, rate_r_};
}

}  // namespace vdt::dynamics
