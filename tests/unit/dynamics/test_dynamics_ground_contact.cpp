#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "vdt/dynamics/cvode_integrator.hpp"
#include "vdt/dynamics/errors.hpp"
#include "vdt/dynamics/ground_contact.hpp"
#include "vdt/dynamics/mass_properties.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rigid_body.hpp"
#include "vdt/dynamics/rk4_integrator.hpp"

namespace vdt::dynamics {
namespace {

constexpr double kSkidDepth = 0.25;  // skid points 25 cm below the CG
constexpr double kFrame = 0.01;      // anchors are updated every 10 ms frame

// Four skid points; deliberately not centred under the CG, so the loads differ per point.
std::vector<Eigen::Vector3d> skids() {
  return {{0.35, -0.30, kSkidDepth},
          {0.35, 0.30, kSkidDepth},
          {-0.25, -0.30, kSkidDepth},
          {-0.25, 0.30, kSkidDepth}};
}

// KP-2 mass properties on skids; the external body force (without gravity) is set by the test.
struct Vehicle {
  RigidBody body{kp2_mass_properties()};
  GroundContact contact{uniform_skid_contact(skids(), 11.828)};
  Eigen::Vector3d push_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d push_ned = Eigen::Vector3d::Zero();  // e.g. a tow rope: fixed in NED
  double peak_normal = 0.0;

  Derivative derivative() {
    return [this](double, ConstStateView x, StateView xdot) {
      const std::span<const double> xs(x.data(), static_cast<std::size_t>(x.size()));
      const ContactLoads c = contact.loads(xs);
      const Eigen::Vector3d push = push_body + body_to_ned(x.data() + rb::kQuaternion).transpose() * push_ned;
      body.derivative(xs, c.force_body + push, c.moment_body,
                      {xdot.data(), static_cast<std::size_t>(xdot.size())});
    };
  }
  // One frame: integrate, sample the load, move the anchors.
  void frame(Integrator& integ, double dt) {
    integ.advance_to(integ.time() + dt);
    const std::span<const double> xs(integ.state().data(), rb::kSize);
    peak_normal = std::max(peak_normal, contact.loads(xs).normal_force);
    contact.update_anchors(xs);
  }
};

Eigen::VectorXd touching_ground(double w_down = 0.0) {
  RigidBodyState s;
  s.position_ned = {0.0, 0.0, -kSkidDepth};  // ground at z = 0, skids touching
  s.velocity_body = {0.0, 0.0, w_down};
  Eigen::VectorXd x(rb::kSize);
  s.pack({x.data(), rb::kSize});
  return x;
}

CvodeOptions contact_options() {
  CvodeOptions o;
  o.relative_tolerance = 1e-8;
  o.absolute_tolerance = 1e-10;
  o.max_step = 0.01;
  return o;
}

struct Motion {
  double max_speed = 0.0, max_rate = 0.0;
  Eigen::Vector3d start, end;
};

// Runs `seconds` of frames and records the largest linear and angular speed seen.
Motion watch(Vehicle& v, Integrator& integ, double seconds) {
  Motion m;
  m.start = integ.state().segment<3>(rb::kPosition);
  const int frames = static_cast<int>(std::lround(seconds / kFrame));
  for (int i = 0; i < frames; ++i) {
    v.frame(integ, kFrame);
    m.max_speed = std::max(m.max_speed, integ.state().segment<3>(rb::kVelocity).norm());
    m.max_rate = std::max(m.max_rate, integ.state().segment<3>(rb::kRate).norm());
  }
  m.end = integ.state().segment<3>(rb::kPosition);
  return m;
}

class RestingVehicle : public ::testing::TestWithParam<bool> {};

TEST_P(RestingVehicle, StaysAtRestWithoutJitterFor60s) {
  Vehicle v;
  const Eigen::VectorXd x0 = touching_ground();
  v.contact.reset_anchors({x0.data(), rb::kSize});
  // Both the default CVODE options and the tight ones used elsewhere in this file.
  CvodeIntegrator integ(v.derivative(), 0.0, x0, GetParam() ? contact_options() : CvodeOptions{});
  watch(v, integ, 3.0);  // settle onto the springs from zero deflection
  const Motion m = watch(v, integ, 60.0);
  EXPECT_LT(m.max_speed, 1e-6);
  EXPECT_LT(m.max_rate, 1e-6);
  EXPECT_LT((m.end - m.start).norm(), 1e-6);
  // Resting on the springs: total normal force equals the weight, deflection near 2 cm.
  const ContactLoads c = v.contact.loads({integ.state().data(), rb::kSize});
  EXPECT_NEAR(c.normal_force, 11.828 * kStandardGravity, 1e-3);
  EXPECT_EQ(c.points_in_contact, 4);
  EXPECT_NEAR(integ.state()(rb::kPosition + 2) + kSkidDepth, 0.02, 0.005);
}
INSTANTIATE_TEST_SUITE_P(DynamicsGroundContact, RestingVehicle, ::testing::Bool());

TEST(DynamicsGroundContact, SubThresholdPushHoldsWithoutCreep) {
  Vehicle v;
  const double weight = 11.828 * kStandardGravity;
  v.push_body = {0.3 * 0.8 * weight, 0.1 * weight, 0.0};  // well inside the static cone
  const Eigen::VectorXd x0 = touching_ground();
  v.contact.reset_anchors({x0.data(), rb::kSize});
  CvodeIntegrator integ(v.derivative(), 0.0, x0, contact_options());
  watch(v, integ, 3.0);
  const Motion m = watch(v, integ, 60.0);
  EXPECT_LT(m.max_speed, 1e-6);
  EXPECT_LT((m.end - m.start).norm(), 1e-6);
  // The tangential springs carry the push with a deflection of order F / (4 k_t) (a few mm).
  const double k_t = v.contact.options().tangential_stiffness;
  EXPECT_GT(m.end.x(), 0.5 * v.push_body.x() / (4.0 * k_t));
  EXPECT_LT(m.end.x(), 2.0 * v.push_body.x() / (4.0 * k_t));
}

TEST(DynamicsGroundContact, PushAboveTheLimitSlidesWithKineticFriction) {
  Vehicle v;
  const double weight = 11.828 * kStandardGravity;
  const double mu_k = v.contact.options().mu_kinetic;
  // Towed horizontally, so the normal load stays the weight while the body pitches on its skids.
  v.push_ned = {1.5 * mu_k * weight, 0.0, 0.0};
  const Eigen::VectorXd x0 = touching_ground();
  v.contact.reset_anchors({x0.data(), rb::kSize});
  CvodeIntegrator integ(v.derivative(), 0.0, x0, contact_options());
  watch(v, integ, 2.0);
  const double u1 = RigidBody::ned_velocity({integ.state().data(), rb::kSize}).x();
  watch(v, integ, 2.0);
  const double u2 = RigidBody::ned_velocity({integ.state().data(), rb::kSize}).x();
  const double expected = (1.5 * mu_k - mu_k) * kStandardGravity;
  EXPECT_GT(u1, 0.5);
  EXPECT_NEAR((u2 - u1) / 2.0, expected, 0.01 * expected);
  const ContactLoads c = v.contact.loads({integ.state().data(), rb::kSize});
  const Eigen::Vector3d f_ned = body_to_ned(integ.state().data() + rb::kQuaternion) * c.force_body;
  EXPECT_NEAR(f_ned.head<2>().norm() / c.normal_force, mu_k, 1e-3);
}

TEST(DynamicsGroundContact, DropAtOneMetrePerSecondStaysBelowFiveGAndSettles) {
  for (bool use_rk4 : {false, true}) {
    Vehicle v;
    const Eigen::VectorXd x0 = touching_ground(1.0);
    v.contact.reset_anchors({x0.data(), rb::kSize});
    std::unique_ptr<Integrator> integ;
    if (use_rk4) {
      integ = std::make_unique<Rk4Integrator>(v.derivative(), 0.0, x0, 0.001);
    } else {
      integ = std::make_unique<CvodeIntegrator>(v.derivative(), 0.0, x0, contact_options());
    }
    for (int i = 0; i < 1000; ++i) v.frame(*integ, 0.001);  // 1 ms sampling of the peak
    const double load_factor = v.peak_normal / (11.828 * kStandardGravity);
    EXPECT_LT(load_factor, 5.0) << (use_rk4 ? "rk4" : "cvode");
    EXPECT_GT(load_factor, 2.0) << (use_rk4 ? "rk4" : "cvode");  // a real impact, not a float
    const Motion m = watch(v, *integ, 5.0);
    EXPECT_LT(integ->state().segment<3>(rb::kVelocity).norm(), 1e-6);
    EXPECT_LT(m.end.z() + kSkidDepth, 0.03);  // settled on the springs, not through the ground
  }
}

TEST(DynamicsGroundContact, NoForceInTheAirAndNoPullWhenLeavingTheGround) {
  GroundContact contact(uniform_skid_contact(skids(), 11.828));
  RigidBodyState s;
  s.position_ned = {0.0, 0.0, -1.0};
  Eigen::VectorXd x(rb::kSize);
  s.pack({x.data(), rb::kSize});
  EXPECT_EQ(contact.loads({x.data(), rb::kSize}).points_in_contact, 0);
  // Slightly compressed but moving up fast: the damper would pull, the model does not.
  s.position_ned.z() = -kSkidDepth + 0.001;
  s.velocity_body.z() = -2.0;
  s.pack({x.data(), rb::kSize});
  const ContactLoads c = contact.loads({x.data(), rb::kSize});
  EXPECT_GE(c.normal_force, 0.0);
  EXPECT_LE(c.force_body.z(), 0.0);
}

TEST(DynamicsGroundContact, RejectsBadParameters) {
  GroundContactOptions o = uniform_skid_contact(skids(), 11.828);
  o.mu_static = 0.1;  // below mu_kinetic
  EXPECT_THROW(GroundContact{o}, InvalidParameter);
  EXPECT_THROW(uniform_skid_contact({}, 11.828), InvalidParameter);
  EXPECT_THROW(uniform_skid_contact(skids(), 11.828, -0.01), InvalidParameter);
}

}  // namespace
}  // namespace vdt::dynamics
