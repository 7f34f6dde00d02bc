#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "vdt/dynamics/dryden.hpp"
#include "vdt/dynamics/errors.hpp"
#include "vdt/dynamics/gust.hpp"
#include "vdt/dynamics/wind.hpp"

namespace vdt::dynamics {
namespace {

TEST(DynamicsGust, OneMinusCosineShape) {
  DiscreteGust g;
  g.start_time = 2.0;
  g.ramp_time = 1.0;
  g.hold_time = 0.5;
  g.amplitude_ned = {0.0, 3.0, -1.0};
  EXPECT_EQ(g.velocity_ned(1.9), Eigen::Vector3d::Zero());
  EXPECT_NEAR(g.velocity_ned(2.5)(1), 1.5, 1e-12);  // half-way up the ramp
  EXPECT_NEAR(g.velocity_ned(2.25)(1), 1.5 * (1.0 - std::cos(std::numbers::pi / 4)), 1e-12);
  EXPECT_NEAR(g.velocity_ned(3.2)(1), 3.0, 1e-12);  // hold
  EXPECT_NEAR(g.velocity_ned(3.2)(2), -1.0, 1e-12);
  EXPECT_NEAR(g.velocity_ned(4.0)(1), 1.5, 1e-12);  // half-way down
  EXPECT_EQ(g.velocity_ned(4.6), Eigen::Vector3d::Zero());
  // Continuous everywhere, including the joins.
  double previous = 0.0;
  for (double t = 1.5; t < 5.0; t += 1e-4) {
    const double v = g.velocity_ned(t)(1);
    ASSERT_LT(std::abs(v - previous), 3.0 * std::numbers::pi / 2.0 * 1e-4 * 1.01);
    previous = v;
  }
  DiscreteGust bad = g;
  bad.ramp_time = 0.0;
  EXPECT_THROW(bad.validate(), InvalidParameter);
}

TEST(DynamicsDryden, LowAltitudeScalesFollowMilF8785C) {
  // At 1000 ft the low-altitude model is isotropic: L = 1000 ft and sigma_u = sigma_v = sigma_w.
  const DrydenScales s = dryden_low_altitude_scales(304.8, 15.0);
  EXPECT_NEAR(s.length_u, 304.8, 1e-9);
  EXPECT_NEAR(s.length_w, 304.8, 1e-9);
  EXPECT_NEAR(s.sigma_w, 1.5, 1e-12);
  EXPECT_NEAR(s.sigma_u, 1.5, 1e-12);
  // At 100 ft: base 0.2593; L_u = 100 / 0.2593^1.2 ft, sigma_u = sigma_w / 0.2593^0.4.
  const DrydenScales low = dryden_low_altitude_scales(30.48, 15.0);
  EXPECT_NEAR(low.length_u / 0.3048, 100.0 / std::pow(0.2593, 1.2), 1e-6);
  EXPECT_NEAR(low.sigma_u, 1.5 / std::pow(0.2593, 0.4), 1e-9);
  EXPECT_GT(low.sigma_u, low.sigma_w);
}

struct Series {
  std::vector<double> u, v, w;
};

Series run(std::uint32_t seed, int n, double dt, double h, double airspeed) {
  DrydenOptions o;
  o.wind_speed_20ft = 10.0;
  o.seed = seed;
  DrydenTurbulence d(o);
  Series s;
  s.u.reserve(n);
  s.v.reserve(n);
  s.w.reserve(n);
  for (int i = 0; i < n; ++i) {
    d.step(dt, h, airspeed);
    const Eigen::Vector3d g = d.velocity();
    s.u.push_back(g(0));
    s.v.push_back(g(1));
    s.w.push_back(g(2));
  }
  return s;
}

double rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return std::sqrt(sum / static_cast<double>(x.size()));
}

double normalised_autocorrelation(const std::vector<double>& x, std::size_t lag) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i + lag < x.size(); ++i) num += x[i] * x[i + lag];
  for (double v : x) den += v * v;
  return num / static_cast<double>(x.size() - lag) / (den / static_cast<double>(x.size()));
}

TEST(DynamicsDryden, LongRunRmsAndCorrelationMatchTheSpecification) {
  const double h = 50.0, airspeed = 25.0, dt = 0.02;
  const int n = 2'000'000;  // 40 000 s, about 5000 longitudinal correlation times
  const Series s = run(42, n, dt, h, airspeed);
  const DrydenScales sc = dryden_low_altitude_scales(h, 10.0);
  EXPECT_NEAR(rms(s.u) / sc.sigma_u, 1.0, 0.04);
  EXPECT_NEAR(rms(s.v) / sc.sigma_v, 1.0, 0.04);
  EXPECT_NEAR(rms(s.w) / sc.sigma_w, 1.0, 0.04);
  // u: exp(-xi/L); v, w: (1 - xi/(2L)) exp(-xi/L). At xi = L: e^-1 and e^-1 / 2.
  const auto lag = [&](double length) {
    return static_cast<std::size_t>(std::lround(length / airspeed / dt));
  };
  EXPECT_NEAR(normalised_autocorrelation(s.u, lag(sc.length_u)), std::exp(-1.0), 0.04);
  EXPECT_NEAR(normalised_autocorrelation(s.v, lag(sc.length_v)), 0.5 * std::exp(-1.0), 0.04);
  EXPECT_NEAR(normalised_autocorrelation(s.w, lag(sc.length_w)), 0.5 * std::exp(-1.0), 0.04);
}

TEST(DynamicsDryden, IsDeterministicForASeed) {
  const Series a = run(7, 1000, 0.01, 30.0, 20.0);
  const Series b = run(7, 1000, 0.01, 30.0, 20.0);
  const Series c = run(8, 1000, 0.01, 30.0, 20.0);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.w, b.w);
  EXPECT_NE(a.u, c.u);
}

TEST(DynamicsDryden, AngularRatesOnlyWithAWingspan) {
  DrydenOptions o;
  o.wind_speed_20ft = 10.0;
  DrydenTurbulence without(o);
  o.wingspan = 2.0;
  DrydenTurbulence with(o);
  double sum_p = 0.0, sum_q = 0.0;
  for (int i = 0; i < 10000; ++i) {
    without.step(0.01, 50.0, 25.0);
    with.step(0.01, 50.0, 25.0);
    EXPECT_EQ(without.angular_rate(), Eigen::Vector3d::Zero());
    sum_p += std::pow(with.angular_rate()(0), 2);
    sum_q += std::pow(with.angular_rate()(1), 2);
    // The rates do not perturb the velocity sequence.
    ASSERT_EQ(without.velocity(), with.velocity());
  }
  EXPECT_GT(sum_p, 0.0);
  EXPECT_GT(sum_q, 0.0);
}

TEST(DynamicsWindField, SumsSteadyGustAndTurbulence) {
  WindOptions o;
  o.steady_ned = {0.0, 5.0, 0.0};  // from the west, blowing east
  DiscreteGust g;
  g.start_time = 1.0;
  g.ramp_time = 0.5;
  g.amplitude_ned = {2.0, 0.0, 0.0};
  o.gusts.push_back(g);
  WindField calm_turbulence(o);
  EXPECT_NEAR(calm_turbulence.turbulence_axis_heading(), std::numbers::pi / 2, 1e-12);
  EXPECT_TRUE(calm_turbulence.sample(0.0).velocity_ned.isApprox(Eigen::Vector3d(0, 5, 0)));
  EXPECT_TRUE(calm_turbulence.sample(1.5).velocity_ned.isApprox(Eigen::Vector3d(2, 5, 0)));

  o.turbulence = DrydenOptions{};
  WindField turbulent(o);
  turbulent.advance_turbulence(0.01, 50.0, 25.0);
  const Eigen::Vector3d diff = turbulent.sample(0.0).velocity_ned - Eigen::Vector3d(0, 5, 0);
  EXPECT_GT(diff.norm(), 0.0);
}

}  // namespace
}  // namespace vdt::dynamics
