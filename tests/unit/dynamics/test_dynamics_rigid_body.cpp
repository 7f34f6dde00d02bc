#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "vdt/dynamics/cvode_integrator.hpp"
#include "vdt/dynamics/errors.hpp"
#include "vdt/dynamics/mass_properties.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rigid_body.hpp"

namespace vdt::dynamics {
namespace {

Derivative unforced(const RigidBody& body) {
  return [&body](double, ConstStateView x, StateView xdot) {
    body.derivative({x.data(), static_cast<std::size_t>(x.size())}, Eigen::Vector3d::Zero(),
                    Eigen::Vector3d::Zero(), {xdot.data(), static_cast<std::size_t>(xdot.size())});
  };
}

std::span<const double> view(ConstStateView x) {
  return {x.data(), static_cast<std::size_t>(x.size())};
}

Eigen::VectorXd packed(const RigidBodyState& s) {
  Eigen::VectorXd x(rb::kSize);
  s.pack({x.data(), static_cast<std::size_t>(x.size())});
  return x;
}

TEST(DynamicsMassProperties, Kp2ProductOfInertiaIsTheIntegralSoTheTensorElementIsPositive) {
  const MassProperties m = kp2_mass_properties();
  EXPECT_DOUBLE_EQ(m.mass(), 11.828);
  EXPECT_DOUBLE_EQ(m.inertia()(0, 2), 0.1564);
  EXPECT_DOUBLE_EQ(m.inertia()(2, 0), 0.1564);
  EXPECT_DOUBLE_EQ(m.ixz_integral(), -0.1564);
  EXPECT_NEAR((m.inertia() * m.inertia_inverse() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);

  InertiaInput tensor{0.7816, 2.073, 1.423, 0.0, 0.1564, 0.0, ProductConvention::kTensorElement};
  EXPECT_TRUE(MassProperties(11.828, tensor).inertia().isApprox(m.inertia()));
}

TEST(DynamicsMassProperties, RejectsUnphysicalInertia) {
  EXPECT_THROW(MassProperties(0.0, {1, 1, 1}), InvalidParameter);
  EXPECT_THROW(MassProperties(1.0, {1, 1, 3}), InvalidParameter);          // triangle inequality
  EXPECT_THROW(MassProperties(1.0, {1, 1, 1, 0, 1.5}), InvalidParameter);  // not positive definite
  try {
    MassProperties(1.0, {-1, 1, 1});
    FAIL();
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("Ixx"), std::string::npos);
  }
}

TEST(DynamicsRigidBody, PackUnpackRoundTripsTheScalarFirstQuaternion) {
  RigidBodyState s;
  s.position_ned = {1, 2, 3};
  s.velocity_body = {4, 5, 6};
  s.attitude = quaternion_from_euler(0.1, -0.2, 0.3);
  s.rate_body = {0.7, 0.8, 0.9};
  const Eigen::VectorXd x = packed(s);
  EXPECT_DOUBLE_EQ(x(rb::kQuaternion), s.attitude.w());
  EXPECT_DOUBLE_EQ(x(rb::kQuaternion + 3), s.attitude.z());
  const RigidBodyState back = RigidBodyState::unpack({x.data(), 13});
  EXPECT_TRUE(back.attitude.isApprox(s.attitude));
  EXPECT_TRUE(back.rate_body.isApprox(s.rate_body));
  const Eigen::Vector3d euler = euler_from_quaternion(back.attitude);
  EXPECT_NEAR(euler(0), 0.1, 1e-14);
  EXPECT_NEAR(euler(1), -0.2, 1e-14);
  EXPECT_NEAR(euler(2), 0.3, 1e-14);
}

TEST(DynamicsRigidBody, ForcesAreBodyFrameAndGravityIsAddedInNed) {
  const RigidBody body(kp2_mass_properties());
  RigidBodyState s;
  s.attitude = quaternion_from_euler(0.0, 0.5, 0.0);  // nose up 0.5 rad
  const Eigen::VectorXd x = packed(s);
  Eigen::VectorXd xdot(13);
  const double weight = 11.828 * kStandardGravity;
  // Thrust along body -z equal to the weight cancels gravity only in the body-z direction.
  body.derivative({x.data(), 13}, Eigen::Vector3d(0, 0, -weight), Eigen::Vector3d::Zero(), {xdot.data(), 13});
  EXPECT_NEAR(xdot(rb::kVelocity + 0), -kStandardGravity * std::sin(0.5), 1e-12);
  EXPECT_NEAR(xdot(rb::kVelocity + 2), kStandardGravity * std::cos(0.5) - kStandardGravity, 1e-12);
}

TEST(DynamicsRigidBody, TumblingFreeFallFollowsHalfGTSquared) {
  const RigidBody body(kp2_mass_properties());
  RigidBodyState s;
  s.attitude = quaternion_from_euler(0.3, -0.4, 1.0);
  s.rate_body = {1.5, -0.7, 2.2};
  CvodeOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-12;
  CvodeIntegrator integ(unforced(body), 0.0, packed(s), opt);
  for (double t = 0.5; t <= 10.0 + 1e-9; t += 0.5) {
    integ.advance_to(t);
    const Eigen::Vector3d p = integ.state().segment<3>(rb::kPosition);
    const double expected = 0.5 * kStandardGravity * t * t;
    ASSERT_NEAR(p.z(), expected, 1e-7 * expected) << "t = " << t;
    ASSERT_NEAR(p.x(), 0.0, 1e-6);
    ASSERT_NEAR(p.y(), 0.0, 1e-6);
    const Eigen::Vector3d v_ned = RigidBody::ned_velocity(view(integ.state()));
    ASSERT_NEAR(v_ned.z(), kStandardGravity * t, 1e-7 * kStandardGravity * t);
  }
}

TEST(DynamicsRigidBody, TorqueFreeTumblingConservesEnergyAndInertialAngularMomentum) {
  const RigidBody body(kp2_mass_properties());
  RigidBodyState s;
  s.attitude = quaternion_from_euler(0.2, 0.1, -0.5);
  // Mostly about the intermediate (y) axis plus the others: the motion is far from a steady spin.
  s.rate_body = {0.8, 2.5, -1.1};
  const Eigen::VectorXd x0 = packed(s);
  const double e0 = body.rotational_kinetic_energy({x0.data(), 13});
  const Eigen::Vector3d h0 = body.angular_momentum_ned({x0.data(), 13});

  CvodeOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-12;
  CvodeIntegrator integ(unforced(body), 0.0, x0, opt);
  double worst_e = 0.0, worst_h = 0.0, worst_norm = 0.0, rate_change = 0.0;
  for (int k = 1; k <= 600; ++k) {
    integ.advance_to(0.1 * k);
    const auto x = view(integ.state());
    worst_e = std::max(worst_e, std::abs(body.rotational_kinetic_energy(x) - e0) / e0);
    worst_h = std::max(worst_h, (body.angular_momentum_ned(x) - h0).norm() / h0.norm());
    worst_norm = std::max(worst_norm, std::abs(integ.state().segment<4>(rb::kQuaternion).norm() - 1.0));
    rate_change = std::max(rate_change, (integ.state().segment<3>(rb::kRate) - s.rate_body).norm());
  }
  EXPECT_GT(rate_change, 1.0);  // the body really tumbles (body rates change by order 1)
  EXPECT_LT(worst_e, 1e-8);
  EXPECT_LT(worst_h, 1e-8);
  EXPECT_LT(worst_norm, 1e-9);
}

TEST(DynamicsRigidBody, NormTermPullsAPerturbedQuaternionBackToUnitWithoutRotatingIt) {
  const RigidBody body(kp2_mass_properties());
  RigidBodyState s;
  s.attitude = quaternion_from_euler(0.2, 0.1, -0.5);
  Eigen::VectorXd x0 = packed(s);
  x0.segment<4>(rb::kQuaternion) *= 1.05;
  CvodeIntegrator integ(unforced(body), 0.0, x0);
  integ.advance_to(5.0);
  const Eigen::Vector4d q = integ.state().segment<4>(rb::kQuaternion);
  EXPECT_NEAR(q.norm(), 1.0, 1e-6);
  EXPECT_TRUE(quaternion_from_array(q.data()).isApprox(s.attitude, 1e-6));
}

TEST(DynamicsRigidBody, RejectsShortStateArrays) {
  const RigidBody body(kp2_mass_properties());
  std::vector<double> x(12, 0.0), xdot(13, 0.0);
  EXPECT_THROW(body.derivative(x, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), xdot), InvalidParameter);
}

}  // namespace
}  // namespace vdt::dynamics
