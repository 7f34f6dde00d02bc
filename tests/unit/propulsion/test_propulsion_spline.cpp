#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "vdt/propulsion/cubic_spline.hpp"
#include "vdt/propulsion/errors.hpp"

namespace vdt::propulsion {
namespace {

double cubic(double x) {
  return 2.0 - 0.5 * x + 0.3 * x * x - 0.02 * x * x * x;
}

TEST(PropulsionSpline, PassesThroughEveryKnotForBothEndConditions) {
  const std::vector<double> x{0.0, 1.0, 2.5, 3.0, 4.5, 7.0};
  const std::vector<double> y{1.0, -2.0, 0.5, 4.0, 3.0, -1.0};
  for (SplineEnd end : {SplineEnd::kNatural, SplineEnd::kNotAKnot}) {
    const CubicSpline s(x, y, end, "test");
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(s.value(x[i]), y[i], 1e-12) << i;
  }
}

TEST(PropulsionSpline, NotAKnotReproducesACubicExactly) {
  // A cubic has continuous third derivative everywhere, so not-a-knot must recover it.
  const std::vector<double> x{-1.0, 0.5, 2.0, 4.0, 4.5, 8.0};
  std::vector<double> y;
  for (double xi : x) y.push_back(cubic(xi));
  const CubicSpline s(x, y, SplineEnd::kNotAKnot, "test");
  for (double v = -1.0; v <= 8.0; v += 0.0625) {
    EXPECT_NEAR(s.value(v), cubic(v), 1e-10) << v;
    EXPECT_NEAR(s.derivative(v), -0.5 + 0.6 * v - 0.06 * v * v, 1e-9) << v;
  }
}

TEST(PropulsionSpline, NaturalHasZeroEndCurvatureAndIsC2AtInteriorKnots) {
  const std::vector<double> x{0.0, 5.0, 10.0, 15.0, 20.0};
  const std::vector<double> y{67.3, 65.5, 60.9, 55.3, 48.8};
  const CubicSpline s(x, y, SplineEnd::kNatural, "test");
  EXPECT_NEAR(s.secondDerivative(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.secondDerivative(20.0), 0.0, 1e-12);
  const double e = 1e-7;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    EXPECT_NEAR(s.derivative(x[i] - e), s.derivative(x[i] + e), 1e-6) << i;
    EXPECT_NEAR(s.secondDerivative(x[i] - e), s.secondDerivative(x[i] + e), 1e-6) << i;
  }
}

TEST(PropulsionSpline, DerivativeMatchesFiniteDifference) {
  const CubicSpline s({0.0, 1.0, 3.0, 4.0}, {0.0, 2.0, 1.0, 5.0}, SplineEnd::kNatural, "test");
  for (double v = 0.05; v < 4.0; v += 0.1) {
    const double h = 1e-6;
    EXPECT_NEAR(s.derivative(v), (s.value(v + h) - s.value(v - h)) / (2 * h), 1e-6) << v;
  }
}

TEST(PropulsionSpline, MaxDerivativeFindsInteriorPeak) {
  // y = 3x - x^3: slope 3 - 3x^2 peaks at x = 0, inside the segment [-0.4, 0.7]. Not-a-knot
  // reproduces the cubic, so the analytic peak is exact.
  std::vector<double> x{-2.0, -1.3, -0.4, 0.7, 1.6, 2.0};
  std::vector<double> y;
  for (double v : x) y.push_back(3 * v - v * v * v);
  const CubicSpline s(x, y, SplineEnd::kNotAKnot, "test");
  EXPECT_NEAR(s.maxDerivative(), 3.0, 1e-9);
  const CubicSpline n(x, y, SplineEnd::kNatural, "test");
  double sampled = -1e9;
  for (double v = -2.0; v <= 2.0; v += 1e-4) sampled = std::max(sampled, n.derivative(v));
  EXPECT_NEAR(n.maxDerivative(), sampled, 1e-6);
}

TEST(PropulsionSpline, RejectsBadKnots) {
  EXPECT_THROW(CubicSpline({0.0, 1.0, 1.0, 2.0}, {0, 1, 2, 3}, SplineEnd::kNatural, "t"), ParameterError);
  EXPECT_THROW(CubicSpline({0.0, 1.0, 2.0}, {0, 1, 2}, SplineEnd::kNotAKnot, "t"), ParameterError);
  EXPECT_THROW(CubicSpline({0.0, 1.0, 2.0}, {0, 1}, SplineEnd::kNatural, "t"), ParameterError);
  try {
    CubicSpline({0.0, 2.0, 1.0, 3.0}, {0, 1, 2, 3}, SplineEnd::kNatural, "tbl");
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "tbl.x[2]");
    EXPECT_EQ(e.value(), 1.0);
  }
}

}  // namespace
}  // namespace vdt::propulsion
