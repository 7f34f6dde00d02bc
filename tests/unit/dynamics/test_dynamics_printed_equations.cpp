#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vdt/dynamics/mass_properties.hpp"
#include "vdt/dynamics/printed_equations.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rigid_body.hpp"

namespace vdt::dynamics {
namespace {

// The seed paper's KP-2 inertia, with its Ixz read as ∫xz dm.
constexpr double kIxx = 0.7816, kIyy = 2.073, kIzz = 1.423, kIxzPaper = -0.1564, kMass = 11.828;

struct Case {
  Eigen::Vector3d uvw, pqr, force, moment;
  double phi, theta, psi;
};

struct Compared {
  printed::Rates paper;
  Eigen::Vector3d velocity_dot, rate_dot;  // RigidBody::derivative
};

Compared compare(const Case& c, double ixz_paper = kIxzPaper) {
  InertiaInput in{kIxx, kIyy, kIzz, 0.0, ixz_paper, 0.0, ProductConvention::kIntegral};
  const RigidBody body(MassProperties(kMass, in));
  RigidBodyState s;
  s.velocity_body = c.uvw;
  s.rate_body = c.pqr;
  s.attitude = quaternion_from_euler(c.phi, c.theta, c.psi);
  Eigen::VectorXd x(13), xdot(13);
  s.pack({x.data(), 13});
  body.derivative({x.data(), 13}, c.force, c.moment, {xdot.data(), 13});

  printed::Inputs p;
  p.mass = kMass;
  p.g = kStandardGravity;
  p.ixx = kIxx;
  p.iyy = kIyy;
  p.izz = kIzz;
  p.ixz = ixz_paper;
  p.velocity_body = c.uvw;
  p.rate_body = c.pqr;
  p.phi = c.phi;
  p.theta = c.theta;
  p.force_body = c.force;
  p.moment_body = c.moment;
  return {printed::seed_equations(p), xdot.segment<3>(rb::kVelocity), xdot.segment<3>(rb::kRate)};
}

Case random_case(std::mt19937& rng) {
  std::uniform_real_distribution<double> speed(-20, 20), rate(-2, 2), force(-50, 50), moment(-5, 5),
      angle(-1.2, 1.2);
  auto v3 = [&](auto& d) { return Eigen::Vector3d(d(rng), d(rng), d(rng)); };
  return {v3(speed), v3(rate), v3(force), v3(moment), angle(rng), angle(rng), angle(rng)};
}

// Differences derived by expanding I w_dot = M - w x (I w) with J = ∫xz dm (docs/DYNAMICS.md):
//   printed p_dot - correct p_dot = [2 Izz (Izz - Iyy) q r + J (Ixx - Iyy + Izz)(Izz - Ixx)/Ixx p q] / G
//   printed w_dot - correct w_dot = 2 p v,   G = Ixx Izz - J^2.
double p_dot_error(const Eigen::Vector3d& pqr, double j) {
  const double g = kIxx * kIzz - j * j;
  const double p = pqr(0), q = pqr(1), r = pqr(2);
  return (2.0 * kIzz * (kIzz - kIyy) * q * r + j * (kIxx - kIyy + kIzz) * (kIzz - kIxx) / kIxx * p * q) / g;
}

TEST(DynamicsPrintedEquations, UDotVDotQDotAndRDotLinesAgreeWithEulersEquation) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Compared r = compare(random_case(rng));
    EXPECT_NEAR(r.paper.velocity_dot(0), r.velocity_dot(0), 1e-11);
    EXPECT_NEAR(r.paper.velocity_dot(1), r.velocity_dot(1), 1e-11);
    EXPECT_NEAR(r.paper.rate_dot(1), r.rate_dot(1), 1e-12);
    EXPECT_NEAR(r.paper.rate_dot(2), r.rate_dot(2), 1e-12);
  }
}

TEST(DynamicsPrintedEquations, QDotMatchesOnlyIfThePapersIxzIsTheIntegralOfXzDm) {
  // Reading the paper's -0.1564 as the tensor element flips the sign of the (r^2 - p^2) term.
  Case c{{20, 1, 2}, {1.0, 0.2, -0.5}, {0, 0, 0}, {0, 0, 0}, 0.1, 0.05, 0.0};
  const Compared as_integral = compare(c, kIxzPaper);
  EXPECT_NEAR(as_integral.paper.rate_dot(1), as_integral.rate_dot(1), 1e-12);
  const Compared as_tensor = compare(c, -kIxzPaper);  // the tensor element -0.1564 means J = +0.1564
  EXPECT_GT(std::abs(as_integral.paper.rate_dot(1) - as_tensor.rate_dot(1)), 0.01);
}

TEST(DynamicsPrintedEquations, WDotHasTheWrongSignOnPV) {
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    const Case c = random_case(rng);
    const Compared r = compare(c);
    EXPECT_NEAR(r.paper.velocity_dot(2) - r.velocity_dot(2), 2.0 * c.pqr(0) * c.uvw(1), 1e-10);
  }
  Case no_pv{{25, 0, 1}, {0.5, 0.3, -0.2}, {1, 2, 3}, {0, 0, 0}, 0.2, 0.1, 0.0};  // v = 0
  const Compared r = compare(no_pv);
  EXPECT_NEAR(r.paper.velocity_dot(2), r.velocity_dot(2), 1e-11);
}

TEST(DynamicsPrintedEquations, PDotDiffersInTheQRSignAndInThePQCouplingScale) {
  std::mt19937 rng(13);
  for (int i = 0; i < 200; ++i) {
    const Case c = random_case(rng);
    const Compared r = compare(c);
    EXPECT_NEAR(r.paper.rate_dot(0) - r.rate_dot(0), p_dot_error(c.pqr, kIxzPaper), 1e-11);
  }
  // Agreement when q = 0 (both qr and pq vanish), even with Ixz and large p, r and moments.
  const Compared no_q = compare({{20, 2, 1}, {1.5, 0.0, -0.8}, {3, 4, 5}, {1, 2, 3}, 0.3, 0.2, 0.1});
  EXPECT_NEAR(no_q.paper.rate_dot(0), no_q.rate_dot(0), 1e-12);
  // With Ixz = 0 the pq error vanishes but the qr sign error remains: p_dot = (Iyy - Izz)/Ixx q r.
  const Compared no_ixz = compare({{20, 0, 0}, {0.0, 0.5, 0.4}, {0, 0, 0}, {0, 0, 0}, 0, 0, 0}, 0.0);
  EXPECT_NEAR(no_ixz.rate_dot(0), (kIyy - kIzz) / kIxx * 0.5 * 0.4, 1e-12);
  EXPECT_NEAR(no_ixz.paper.rate_dot(0), -no_ixz.rate_dot(0), 1e-12);
  // At Ixz = 0 and pure pitch-yaw-free rates (qr = 0) the line is right.
  const Compared roll_only = compare({{20, 0, 0}, {0.7, 0.0, 0.0}, {0, 0, 0}, {0.4, 0, 0}, 0, 0, 0}, 0.0);
  EXPECT_NEAR(roll_only.paper.rate_dot(0), roll_only.rate_dot(0), 1e-12);
}

TEST(DynamicsPrintedEquations, PrintedRatesDoNotConserveTorqueFreeKineticEnergy) {
  // d/dt (1/2 w' I w) = w' I w_dot must vanish without moments; it does for Euler's equation.
  const MassProperties m = kp2_mass_properties();
  const Case c{{20, 0, 0}, {0.8, 1.2, -0.6}, {0, 0, 0}, {0, 0, 0}, 0, 0, 0};
  const Compared r = compare(c);
  const double correct_power = c.pqr.dot(m.inertia() * r.rate_dot);
  const double printed_power = c.pqr.dot(m.inertia() * r.paper.rate_dot);
  EXPECT_NEAR(correct_power, 0.0, 1e-12);
  EXPECT_GT(std::abs(printed_power), 0.1);
}

}  // namespace
}  // namespace vdt::dynamics
