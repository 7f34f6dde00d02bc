#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "aero_test_db.hpp"
#include "vdt/aero/body_loads.hpp"

namespace vdt::aero {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Vector3d velocity(double v, double alpha, double beta) {
  return v *
         Eigen::Vector3d(std::cos(alpha) * std::cos(beta), std::sin(beta), std::sin(alpha) * std::cos(beta));
}

TEST(AeroBodyLoads, AirDataRecoversTheAnglesOverTheWholeSphere) {
  for (double alpha = -kPi + 0.01; alpha <= kPi; alpha += 0.05) {
    for (double beta = -1.5; beta <= 1.5; beta += 0.1) {
      const AirData a = air_data(velocity(17.0, alpha, beta));
      EXPECT_NEAR(a.airspeed_mps, 17.0, 1e-12);
      EXPECT_NEAR(a.alpha_rad, alpha, 1e-12);
      EXPECT_NEAR(a.beta_rad, beta, 1e-12);
    }
  }
  // Backward flight: alpha = pi, and hover descent: alpha = +pi/2.
  EXPECT_NEAR(air_data({-5.0, 0.0, 0.0}).alpha_rad, kPi, 1e-15);
  EXPECT_NEAR(air_data({0.0, 0.0, 3.0}).alpha_rad, kPi / 2, 1e-15);
  EXPECT_NEAR(air_data({0.0, 4.0, 0.0}).beta_rad, kPi / 2, 1e-15);
  const AirData still = air_data(Eigen::Vector3d::Zero());
  EXPECT_EQ(still.airspeed_mps, 0.0);
  EXPECT_EQ(still.alpha_rad, 0.0);
}

TEST(AeroBodyLoads, WindToBodyIsARotationWhoseXAxisIsTheVelocity) {
  for (double alpha : {-3.0, -1.0, 0.0, 0.3, 2.0}) {
    for (double beta : {-1.2, 0.0, 0.4}) {
      const Eigen::Matrix3d r = wind_to_body(alpha, beta);
      EXPECT_TRUE((r.transpose() * r).isIdentity(1e-14));
      EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
      EXPECT_TRUE(r.col(0).isApprox(velocity(1.0, alpha, beta), 1e-14));
      // The wind z axis stays in the body symmetry plane (the lift acts in it).
      EXPECT_NEAR(r(1, 2), 0.0, 1e-15);
    }
  }
}

TEST(AeroBodyLoads, ForcesPointWhereTheCoefficientsSay) {
  const ReferenceGeometry ref = test::test_reference();
  const double qbar = 382.8;
  const double qs = qbar * ref.area_m2;
  const double alpha = 0.2, beta = -0.15;
  const Eigen::Vector3d dir = velocity(1.0, alpha, beta);
  Coefficients drag;
  drag.CD = 0.05;
  const BodyLoads d = body_loads(drag, alpha, beta, qbar, ref);
  EXPECT_TRUE(d.force_N.isApprox(-qs * 0.05 * dir, 1e-13));
  Coefficients lift;
  lift.CL = 0.8;
  const BodyLoads l = body_loads(lift, alpha, beta, qbar, ref);
  EXPECT_NEAR(l.force_N.dot(dir), 0.0, 1e-12);
  EXPECT_NEAR(l.force_N.norm(), qs * 0.8, 1e-10);
  EXPECT_NEAR(l.force_N.y(), 0.0, 1e-12);
  EXPECT_LT(l.force_N.z(), 0.0);  // up, at small alpha
  Coefficients side;
  side.CY = 0.1;
  const BodyLoads s = body_loads(side, 0.0, 0.0, qbar, ref);
  EXPECT_TRUE(s.force_N.isApprox(Eigen::Vector3d(0.0, qs * 0.1, 0.0), 1e-13));
  Coefficients moments;
  moments.Cl = 0.01;
  moments.Cm = -0.02;
  moments.Cn = 0.03;
  const BodyLoads m = body_loads(moments, alpha, beta, qbar, ref);
  EXPECT_TRUE(m.moment_Nm.isApprox(
      qs * Eigen::Vector3d(ref.span_m * 0.01, ref.chord_m * -0.02, ref.span_m * 0.03), 1e-13));
  EXPECT_TRUE(m.force_N.isZero());
  EXPECT_EQ(m.reference_point_m, ref.moment_reference_point_m);
}

TEST(AeroBodyLoads, MomentTransferUsesTheLeverArm) {
  BodyLoads loads;
  loads.force_N = Eigen::Vector3d(0.0, 0.0, -10.0);  // 10 N up
  loads.reference_point_m = Eigen::Vector3d(0.05, 0.0, -0.10);
  const BodyLoads about_cg = about_point(loads, Eigen::Vector3d::Zero());
  // Lift 5 cm ahead of the CG pitches the nose up: +0.5 N m.
  EXPECT_NEAR(about_cg.moment_Nm.y(), 0.5, 1e-15);
  EXPECT_NEAR(about_cg.moment_Nm.x(), 0.0, 1e-15);
  // Back again.
  const BodyLoads back = about_point(about_cg, loads.reference_point_m);
  EXPECT_TRUE(back.moment_Nm.isZero(1e-15));
}

TEST(AeroBodyLoads, RatesAreNormalisedWithSpanAndChord) {
  const ReferenceGeometry ref = test::test_reference();
  const auto r = nondimensional_rates({0.5, -0.2, 0.1}, 25.0, ref);
  EXPECT_DOUBLE_EQ(r.p_hat, 2.0 * 0.5 / 50.0);
  EXPECT_DOUBLE_EQ(r.q_hat, 0.2995 * -0.2 / 50.0);
  EXPECT_DOUBLE_EQ(r.r_hat, 2.0 * 0.1 / 50.0);  // b, not c (the seed paper prints c r / 2V)
  const auto zero = nondimensional_rates({0.5, -0.2, 0.1}, 0.0, ref);
  EXPECT_EQ(zero.p_hat, 0.0);
  EXPECT_EQ(zero.r_hat, 0.0);
  const AeroQuery q = make_query(air_data(velocity(25.0, 0.1, 0.02)), 0.07, r, 0.01, 0.02, 0.03);
  EXPECT_NEAR(q.alpha, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(q.q_hat, r.q_hat);
  EXPECT_DOUBLE_EQ(q.delta_r, 0.03);
}

}  // namespace
}  // namespace vdt::aero
