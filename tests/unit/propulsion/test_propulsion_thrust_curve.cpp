#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vdt/propulsion/errors.hpp"
#include "vdt/propulsion/propeller.hpp"

namespace vdt::propulsion {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Inflow of zero thrust implied by the parameters: J0 * n_ref * D.
double statedZeroInflow(const PropellerParams& p) {
  return p.zero_thrust_advance_ratio * p.reference_speed_rpm / 60.0 * p.diameter_m;
}

TEST(PropulsionThrustCurve, ReproducesWindTunnelPointsExactly) {
  const PropellerParams p;
  const Propeller prop(p);
  const auto& t = p.thrust_table;
  ASSERT_EQ(t.inflow_mps.size(), 5u);
  for (std::size_t i = 0; i < t.inflow_mps.size(); ++i) {
    EXPECT_NEAR(prop.curve().thrust(t.inflow_mps[i]), t.max_thrust_n[i], 1e-9) << t.inflow_mps[i];
    // Full throttle at the reference speed and density is the wind-tunnel condition.
    const PropellerLoads l = prop.loads(prop.referenceOmega(), t.inflow_mps[i], p.reference_density_kgm3);
    EXPECT_NEAR(l.thrust_n, t.max_thrust_n[i], 1e-9) << t.inflow_mps[i];
  }
}

TEST(PropulsionThrustCurve, FallsMonotonicallyAbove20AndReachesZeroAtStatedInflow) {
  const PropellerParams p;
  const Propeller prop(p);
  const MaxThrustCurve& c = prop.curve();
  const double v0 = statedZeroInflow(p);
  EXPECT_NEAR(c.zeroThrustInflow(), v0, 1e-12);
  EXPECT_GT(v0, 38.0);  // J0 = 0.6 at 10,600 rpm and 0.381 m: about 40.4 m/s
  EXPECT_LT(v0, 43.0);
  double previous = c.thrust(20.0);
  for (double v = 20.01; v < v0 - 1e-9; v += 0.01) {
    const double t = c.thrust(v);
    EXPECT_LT(t, previous) << v;  // strictly falling up to the zero point
    EXPECT_GT(t, 0.0) << v;
    EXPECT_LT(c.slope(v), 0.0) << v;
    previous = t;
  }
  EXPECT_NEAR(c.thrust(v0), 0.0, 1e-12);
  EXPECT_GT(c.thrust(v0 - 1e-3), 0.0);
  for (double v = v0; v < 200.0; v += 0.5) EXPECT_EQ(c.thrust(v), 0.0) << v;  // never upward
}

TEST(PropulsionThrustCurve, NeverIncreasesWithInflowAnywhere) {
  const Propeller prop{PropellerParams{}};
  double previous = prop.curve().thrust(-30.0);
  for (double v = -30.0; v < 120.0; v += 0.005) {
    const double t = prop.curve().thrust(v);
    EXPECT_LE(t, previous + 1e-12) << v;
    previous = t;
  }
}

TEST(PropulsionThrustCurve, ValueAndSlopeContinuousAt20) {
  const Propeller prop{PropellerParams{}};
  const MaxThrustCurve& c = prop.curve();
  const double e = 1e-6;
  EXPECT_NEAR(c.thrust(20.0 - e), c.thrust(20.0 + e), 1e-5);
  // Slopes from finite differences on each side, independent of slope().
  const double h = 1e-4;
  const double left = (c.thrust(20.0) - c.thrust(20.0 - h)) / h;
  const double right = (c.thrust(20.0 + h) - c.thrust(20.0)) / h;
  EXPECT_NEAR(left, right, 1e-4);
  EXPECT_NEAR(c.slope(20.0 - e), c.slope(20.0 + e), 1e-5);
  EXPECT_LT(left, 0.0);
}

TEST(PropulsionThrustCurve, NegativeInflowHoldsStaticThrust) {
  const Propeller prop{PropellerParams{}};
  for (double v : {-0.1, -5.0, -25.0}) EXPECT_EQ(prop.curve().thrust(v), 67.3) << v;
  EXPECT_EQ(prop.curve().slope(-1.0), 0.0);
}

TEST(PropulsionThrustCurve, NotAKnotSplineOfThisTableIsRejectedBecauseItRisesNearZero) {
  PropellerParams p;
  p.thrust_table.spline_end = SplineEnd::kNotAKnot;
  try {
    const Propeller prop(p);
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "thrust_table.spline_end");
  }
}

TEST(PropulsionPropeller, AdvanceRatioSimilarityAndDensityScaling) {
  const PropellerParams p;
  const Propeller prop(p);
  for (double s : {0.3, 0.65, 1.0, 1.1}) {
    for (double v : {0.0, 3.0, 12.0, 25.0}) {
      const PropellerLoads l = prop.loads(s * prop.referenceOmega(), s * v, 1.225);
      EXPECT_NEAR(l.thrust_n, s * s * prop.curve().thrust(v), 1e-9) << s << " " << v;
      const double n = s * p.reference_speed_rpm / 60.0;
      EXPECT_NEAR(l.advance_ratio, s * v / (n * p.diameter_m), 1e-12);
    }
  }
  const PropellerLoads sea = prop.loads(prop.referenceOmega(), 10.0, 1.225);
  const PropellerLoads high = prop.loads(prop.referenceOmega(), 10.0, 1.0);
  EXPECT_NEAR(high.thrust_n / sea.thrust_n, 1.0 / 1.225, 1e-12);
  EXPECT_NEAR(high.torque_nm / sea.torque_nm, 1.0 / 1.225, 1e-12);
}

TEST(PropulsionPropeller, ZeroThrustAtStatedAdvanceRatioForAnySpeed) {
  const PropellerParams p;
  const Propeller prop(p);
  for (double omega : {300.0, 700.0, 1100.0}) {
    const double n = omega / kTwoPi;
    const double v0 = p.zero_thrust_advance_ratio * n * p.diameter_m;
    EXPECT_NEAR(prop.loads(omega, v0, 1.225).thrust_n, 0.0, 1e-9) << omega;
    EXPECT_GT(prop.loads(omega, 0.98 * v0, 1.225).thrust_n, 0.0) << omega;
    // Windmilling region: no thrust, but the shaft still needs profile torque.
    const PropellerLoads beyond = prop.loads(omega, 1.5 * v0, 1.225);
    EXPECT_EQ(beyond.thrust_n, 0.0);
    EXPECT_GT(beyond.torque_nm, 0.0);
  }
}

TEST(PropulsionPropeller, CoefficientsConsistentWithKp2Map) {
  const PropellerParams p;
  const Propeller prop(p);
  const double n = p.reference_speed_rpm / 60.0;
  // T = CT rho n^2 D^4 with the table's static point.
  EXPECT_NEAR(prop.staticThrustCoefficient() * 1.225 * n * n * std::pow(p.diameter_m, 4), 67.3, 1e-9);
  // For the 15 in prop CT0 is higher than the 16 in map's 0.0645 by (16/15)^4 at the same rpm.
  EXPECT_NEAR(prop.staticThrustCoefficient(), 0.0645 * std::pow(0.4064 / 0.381, 4), 0.002);
  // Shaft power at the reference point: P = Q omega = CP rho n^3 D^5.
  const double power = prop.referenceTorque() * prop.referenceOmega();
  EXPECT_NEAR(power, prop.staticPowerCoefficient() * 1.225 * n * n * n * std::pow(p.diameter_m, 5), 1e-9);
  // Thrust ratio at J = 0.4 against the map's CT(0.4)/CT(0) = 0.0308/0.0645: the table, taken at
  // constant rpm, falls a little slower (its rpm rose with inflow); agreement within 20 %.
  const double v04 = 0.4 * n * p.diameter_m;
  const double ratio = prop.curve().thrust(v04) / prop.curve().staticThrust();
  EXPECT_NEAR(ratio / (0.0308 / 0.0645), 1.0, 0.2);
}

TEST(PropulsionPropeller, StoppedRotorMakesNothing) {
  const Propeller prop{PropellerParams{}};
  const PropellerLoads l = prop.loads(0.0, 10.0, 1.225);
  EXPECT_EQ(l.thrust_n, 0.0);
  EXPECT_EQ(l.torque_nm, 0.0);
}

}  // namespace
}  // namespace vdt::propulsion
