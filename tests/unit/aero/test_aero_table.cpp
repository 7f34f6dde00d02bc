#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "vdt/aero/error.hpp"
#include "vdt/aero/table.hpp"

namespace vdt::aero {
namespace {

std::vector<TableAxis> four_axes() {
  // Deliberately non-uniform spacing.
  return {{AxisKind::kAlpha, {-1.0, -0.3, 0.0, 0.05, 0.6, 1.5}},
          {AxisKind::kBeta, {-0.4, 0.1, 0.35}},
          {AxisKind::kMach, {0.0, 0.1, 0.3, 0.31}},
          {AxisKind::kDelta, {-0.5, 0.5}}};
}

template <class F>
Table tabulate(const std::vector<TableAxis>& axes, F f, Interpolation interpolation) {
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.breakpoints.size();
  std::vector<double> data(total);
  std::vector<double> x(axes.size());
  for (std::size_t flat = 0; flat < total; ++flat) {
    std::size_t rest = flat;
    for (std::size_t d = axes.size(); d-- > 0;) {
      x[d] = axes[d].breakpoints[rest % axes[d].breakpoints.size()];
      rest /= axes[d].breakpoints.size();
    }
    data[flat] = f(x);
  }
  return Table("CL_0", axes, std::move(data), interpolation);
}

double affine(const std::vector<double>& x) {
  return 0.3 + 2.0 * x[0] - 1.5 * x[1] + 0.7 * x[2] - 0.2 * x[3];
}
double multilinear(const std::vector<double>& x) {
  return 1.0 + x[0] * x[1] - 2.0 * x[1] * x[2] + 0.5 * x[0] * x[2] * x[3] + x[0] * x[1] * x[2] * x[3];
}

std::vector<double> random_inside(const std::vector<TableAxis>& axes, std::mt19937& rng) {
  std::vector<double> x;
  for (const auto& a : axes) {
    std::uniform_real_distribution<double> u(a.breakpoints.front(), a.breakpoints.back());
    x.push_back(u(rng));
  }
  return x;
}

TEST(AeroTable, LinearIsExactOnAffineAndMultilinearData) {
  const auto axes = four_axes();
  const Table a = tabulate(axes, affine, Interpolation::kLinear);
  const Table m = tabulate(axes, multilinear, Interpolation::kLinear);
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const auto x = random_inside(axes, rng);
    EXPECT_NEAR(a.evaluate(x).value, affine(x), 1e-13);
    EXPECT_NEAR(m.evaluate(x).value, multilinear(x), 1e-13);
    EXPECT_EQ(a.evaluate(x).clamped_axes, 0);
  }
}

TEST(AeroTable, PchipIsExactOnAffineData) {
  const auto axes = four_axes();
  const Table a = tabulate(axes, affine, Interpolation::kPchip);
  std::mt19937 rng(11);
  for (int i = 0; i < 2000; ++i) {
    const auto x = random_inside(axes, rng);
    EXPECT_NEAR(a.evaluate(x).value, affine(x), 1e-12);
  }
}

TEST(AeroTable, BothMethodsReproduceTheNodes) {
  const auto axes = four_axes();
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  auto noisy = [&](const std::vector<double>&) { return n(rng); };
  for (const auto interp : {Interpolation::kLinear, Interpolation::kPchip}) {
    const Table t = tabulate(axes, noisy, interp);
    std::size_t flat = 0;
    for (double a : axes[0].breakpoints)
      for (double b : axes[1].breakpoints)
        for (double m : axes[2].breakpoints)
          for (double d : axes[3].breakpoints) {
            const std::vector<double> x{a, b, m, d};
            EXPECT_NEAR(t.evaluate(x).value, t.data()[flat++], 1e-14);
          }
  }
}

// A 1-D table with kinks: PCHIP must be C1 at every node, linear interpolation is not (which shows the check
// is able to fail).
TEST(AeroTable, PchipIsContinuouslyDifferentiableAcrossNodes) {
  const std::vector<double> x{-2.0, -1.1, -0.4, 0.0, 0.3, 1.0, 1.2, 2.5};
  std::vector<double> y;
  for (double v : x) y.push_back(std::fabs(v) + 0.3 * std::sin(3.0 * v));
  const Table pchip("CL_0", {{AxisKind::kAlpha, x}}, y, Interpolation::kPchip);
  const Table linear("CL_0", {{AxisKind::kAlpha, x}}, y, Interpolation::kLinear);
  const double h = 1e-6;
  double worst_pchip = 0.0, worst_linear = 0.0;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    auto slopes = [&](const Table& t) {
      const double at = t.evaluate(std::vector{x[i]}).value;
      const double left = (at - t.evaluate(std::vector{x[i] - h}).value) / h;
      const double right = (t.evaluate(std::vector{x[i] + h}).value - at) / h;
      EXPECT_NEAR(t.evaluate(std::vector{x[i] - 1e-12}).value, at, 1e-10) << "value jump at node " << i;
      return std::fabs(left - right);
    };
    worst_pchip = std::max(worst_pchip, slopes(pchip));
    worst_linear = std::max(worst_linear, slopes(linear));
  }
  // One-sided differences of a C1 cubic differ by O(h * f''), here well under 1e-4.
  EXPECT_LT(worst_pchip, 1e-4);
  EXPECT_GT(worst_linear, 0.1);
}

TEST(AeroTable, PchipDoesNotOvershootMonotoneData) {
  // A step-like, monotone data set: Catmull-Rom or a natural spline would ring here.
  const std::vector<double> x{0.0, 1.0, 2.0, 2.2, 2.4, 4.0, 6.0};
  const std::vector<double> y{0.0, 0.0, 0.05, 0.9, 1.0, 1.0, 1.02};
  const Table t("CL_0", {{AxisKind::kAlpha, x}}, y, Interpolation::kPchip);
  double previous = -1.0;
  for (double q = 0.0; q <= 6.0; q += 0.001) {
    const double v = t.evaluate(std::vector{q}).value;
    EXPECT_GE(v, previous - 1e-15) << "not monotone at " << q;
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.02);
    previous = v;
  }
}

TEST(AeroTable, PchipIsContinuousAcrossCellsIn3D) {
  const std::vector<TableAxis> axes{{AxisKind::kAlpha, {-1.0, -0.2, 0.3, 0.8, 1.0}},
                                    {AxisKind::kBeta, {-0.5, 0.0, 0.4}},
                                    {AxisKind::kMach, {0.0, 0.15, 0.3}}};
  auto f = [](const std::vector<double>& v) { return std::sin(3 * v[0]) * std::cos(2 * v[1]) + v[2] * v[2]; };
  const Table t = tabulate(axes, f, Interpolation::kPchip);
  for (double a : axes[0].breakpoints) {
    for (double b : {-0.37, 0.0, 0.21}) {
      const double below = t.evaluate(std::vector{a - 1e-10, b, 0.1}).value;
      const double above = t.evaluate(std::vector{a + 1e-10, b, 0.1}).value;
      EXPECT_NEAR(below, above, 1e-8);
    }
  }
}

TEST(AeroTable, OutsideQueriesAreClampedToTheEdgeAndFlagged) {
  const std::vector<TableAxis> axes{{AxisKind::kAlpha, {-0.2, 0.0, 0.3}}, {AxisKind::kMach, {0.0, 0.3}}};
  const Table t = tabulate(
      axes, [](const std::vector<double>& v) { return 1.0 + 3.0 * v[0] + v[1]; }, Interpolation::kLinear);
  const auto low = t.evaluate(std::vector{-1.0, 0.1});
  EXPECT_DOUBLE_EQ(low.value, 1.0 + 3.0 * -0.2 + 0.1);
  EXPECT_EQ(low.clamped_axes, 0b01);
  const auto high = t.evaluate(std::vector{0.1, 0.9});
  EXPECT_DOUBLE_EQ(high.value, 1.0 + 0.3 + 0.3);
  EXPECT_EQ(high.clamped_axes, 0b10);
  const auto both = t.evaluate(std::vector{0.5, -0.1});
  EXPECT_DOUBLE_EQ(both.value, 1.0 + 0.9);
  EXPECT_EQ(both.clamped_axes, 0b11);
  // Exactly on the edge is inside, not clamped.
  const auto edge = t.evaluate(std::vector{0.3, 0.3});
  EXPECT_EQ(edge.clamped_axes, 0);
  EXPECT_DOUBLE_EQ(edge.value, 1.0 + 0.9 + 0.3);
  const auto nan = t.evaluate(std::vector{std::numeric_limits<double>::quiet_NaN(), 0.1});
  EXPECT_TRUE(nan.non_finite);
  EXPECT_TRUE(std::isnan(nan.value));
  EXPECT_THROW((void)t.evaluate(std::vector{0.1}), std::invalid_argument);
}

TEST(AeroTable, LocateFindsTheCell) {
  const std::vector<double> bp{0.0, 1.0, 3.0, 7.0};
  auto l = locate(bp, 2.0);
  EXPECT_EQ(l.index, 1u);
  EXPECT_DOUBLE_EQ(l.t, 0.5);
  l = locate(bp, 7.0);
  EXPECT_EQ(l.index, 2u);
  EXPECT_DOUBLE_EQ(l.t, 1.0);
  EXPECT_FALSE(l.clamped);
  l = locate(bp, 3.0);
  EXPECT_EQ(l.index, 2u);
  EXPECT_DOUBLE_EQ(l.t, 0.0);
  l = locate(bp, 1e9);
  EXPECT_TRUE(l.clamped);
  EXPECT_EQ(l.index, 2u);
  l = locate(bp, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(l.clamped);
  EXPECT_EQ(l.index, 0u);
  EXPECT_DOUBLE_EQ(l.t, 0.0);
}

void expect_table_error(const std::function<void()>& build, const std::string& reason_part) {
  try {
    build();
    FAIL() << "no AeroDbError; expected one containing '" << reason_part << "'";
  } catch (const AeroDbError& e) {
    EXPECT_EQ(e.table(), "CL_0");
    EXPECT_NE(e.reason().find(reason_part), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CL_0"), std::string::npos);
  }
}

TEST(AeroTable, ConstructionRejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  using V = std::vector<double>;
  expect_table_error(
      [] {
        Table("CL_0", {{AxisKind::kAlpha, {0.0, 0.2, 0.1}}}, V{1, 2, 3});
      },
      "not strictly increasing at index 2");
  expect_table_error(
      [] {
        Table("CL_0", {{AxisKind::kAlpha, {0.0, 0.0}}}, V{1, 2});
      },
      "not strictly increasing");
  expect_table_error([&] { Table("CL_0", {{AxisKind::kAlpha, {0.0, nan}}}, V{1, 2}); }, "not finite");
  expect_table_error(
      [&] {
        Table("CL_0", {{AxisKind::kAlpha, {0.0, 1.0}}}, V{1, inf});
      },
      "data[1] is not finite");
  expect_table_error(
      [&] {
        Table("CL_0", {{AxisKind::kAlpha, {0.0, 1.0}}}, V{nan, 1});
      },
      "data[0] is not finite");
  expect_table_error([] { Table("CL_0", {{AxisKind::kAlpha, {0.0, 1.0}}}, V{1, 2, 3}); }, "shape mismatch");
  expect_table_error(
      [] {
        Table("CL_0", {{AxisKind::kAlpha, {0.0, 1.0}}, {AxisKind::kMach, {0.0, 0.1}}}, V{1, 2, 3});
      },
      "(2 x 2) need 4");
  expect_table_error([] { Table("CL_0", {{AxisKind::kAlpha, {0.0}}}, V{1}); }, "at least 2");
  expect_table_error(
      [] {
        Table("CL_0", {{AxisKind::kAlpha, {0.0, 1.0}}, {AxisKind::kAlpha, {0.0, 1.0}}}, V{1, 2, 3, 4});
      },
      "appears twice");
  expect_table_error([] { Table("CL_0", {}, V{}); }, "1 to 4 are supported");
}

}  // namespace
}  // namespace vdt::aero
