#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vdt/dynamics/cvode_integrator.hpp"
#include "vdt/dynamics/errors.hpp"
#include "vdt/dynamics/mass_properties.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rigid_body.hpp"
#include "vdt/dynamics/rk4_integrator.hpp"

namespace vdt::dynamics {
namespace {

// Damped oscillator x'' + 2 z w x' + w^2 x = 0 with a known closed form.
constexpr double kW = 3.0, kZ = 0.1;
void oscillator(double, ConstStateView x, StateView xdot) {
  xdot(0) = x(1);
  xdot(1) = -2.0 * kZ * kW * x(1) - kW * kW * x(0);
}
double oscillator_exact(double t) {
  const double wd = kW * std::sqrt(1.0 - kZ * kZ);
  return std::exp(-kZ * kW * t) * (std::cos(wd * t) + kZ * kW / wd * std::sin(wd * t));
}

TEST(DynamicsIntegrators, Rk4IsFourthOrder) {
  const Eigen::VectorXd x0 = Eigen::Vector2d(1.0, 0.0);
  double errors[2];
  const double steps[2] = {0.02, 0.01};
  for (int i = 0; i < 2; ++i) {
    Rk4Integrator rk(oscillator, 0.0, x0, steps[i]);
    rk.advance_to(5.0);
    errors[i] = std::abs(rk.state()(0) - oscillator_exact(5.0));
  }
  EXPECT_NEAR(errors[0] / errors[1], 16.0, 1.5);
}

TEST(DynamicsIntegrators, CvodeAdamsAndBdfMeetTheirTolerance) {
  const Eigen::VectorXd x0 = Eigen::Vector2d(1.0, 0.0);
  for (CvodeMethod method : {CvodeMethod::kAdamsFixedPoint, CvodeMethod::kBdfNewtonDense}) {
    CvodeOptions opt;
    opt.method = method;
    opt.relative_tolerance = 1e-9;
    opt.absolute_tolerance = 1e-11;
    CvodeIntegrator cv(oscillator, 0.0, x0, opt);
    double worst = 0.0;
    for (int k = 1; k <= 100; ++k) {
      cv.advance_to(0.05 * k);
      EXPECT_DOUBLE_EQ(cv.time(), 0.05 * k);
      worst = std::max(worst, std::abs(cv.state()(0) - oscillator_exact(0.05 * k)));
    }
    EXPECT_LT(worst, 1e-7);
    EXPECT_GT(cv.stats().steps, 10);
  }
}

TEST(DynamicsIntegrators, CvodeNeverStepsPastTheRequestedTime) {
  // An input switched on at t = 1 must not be seen before t = 1: the RHS records the latest time.
  double latest = 0.0;
  double input = 0.0;
  auto f = [&](double t, ConstStateView, StateView xdot) {
    latest = std::max(latest, t);
    xdot(0) = input;
  };
  CvodeIntegrator cv(f, 0.0, Eigen::VectorXd::Zero(1));
  cv.advance_to(1.0);
  EXPECT_LE(latest, 1.0);
  input = 2.0;
  cv.advance_to(1.5);
  EXPECT_NEAR(cv.state()(0), 1.0, 1e-6);  // 2 * 0.5, none of it before t = 1
}

TEST(DynamicsIntegrators, WithoutStopTimeCvodeInterpolatesFromBeyondTheTarget) {
  double latest = 0.0;
  auto f = [&](double t, ConstStateView x, StateView xdot) {
    latest = std::max(latest, t);
    xdot(0) = -x(0);
  };
  CvodeOptions opt;
  opt.stop_at_target = false;
  opt.max_step = 0.2;
  CvodeIntegrator cv(f, 0.0, Eigen::VectorXd::Ones(1), opt);
  for (int k = 1; k <= 100; ++k) cv.advance_to(0.01 * k);
  EXPECT_GT(latest, 1.0);  // the last internal step crossed t = 1
  EXPECT_NEAR(cv.state()(0), std::exp(-1.0), 1e-5);
  EXPECT_LT(cv.stats().steps, 100);  // fewer steps than frames
  cv.set_max_step(0.001);
  EXPECT_DOUBLE_EQ(cv.options().max_step, 0.001);
  const long before = cv.stats().steps;
  EXPECT_DOUBLE_EQ(cv.time(), 1.0);
  cv.advance_to(2.0);  // restarted at t = 1, so 1 s of steps no longer than 1 ms
  EXPECT_GE(cv.stats().steps - before, 1000);
  EXPECT_GT(before, 0);
  EXPECT_NEAR(cv.state()(0), std::exp(-2.0), 1e-5);
  EXPECT_THROW(cv.set_max_step(-1.0), InvalidParameter);
}

TEST(DynamicsIntegrators, Rk4AndCvodeAgreeOnATumblingRigidBodyWithAppendedStates) {
  // 13 rigid-body states plus two appended first-order lags (stand-ins for motor states).
  const RigidBody body(kp2_mass_properties());
  auto f = [&body](double t, ConstStateView x, StateView xdot) {
    const Eigen::Vector3d moment(0.2 * std::sin(t), 0.1, -0.05 * std::cos(2 * t));
    body.derivative({x.data(), 13}, Eigen::Vector3d(5.0, 0.0, -100.0), moment, {xdot.data(), 13});
    xdot(13) = (1.0 - x(13)) / 0.05;
    xdot(14) = (x(13) - x(14)) / 0.2;
  };
  RigidBodyState s;
  s.velocity_body = {10, 0, 1};
  s.rate_body = {0.5, -0.3, 0.8};
  s.attitude = quaternion_from_euler(0.1, 0.2, 0.3);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(15);
  s.pack({x0.data(), 15});

  CvodeOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-12;
  CvodeIntegrator cv(f, 0.0, x0, opt);
  Rk4Integrator rk(f, 0.0, x0, 0.001);
  EXPECT_EQ(cv.size(), 15);
  EXPECT_EQ(rk.size(), 15);
  for (int k = 1; k <= 100; ++k) {
    cv.advance_to(0.1 * k);
    rk.advance_to(0.1 * k);
  }
  EXPECT_LT((cv.state() - rk.state()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(cv.state()(14), rk.state()(14), 1e-9);
  EXPECT_GT(cv.state().segment<3>(0).norm(), 10.0);  // it moved
}

TEST(DynamicsIntegrators, ReinitRestartsFromTheGivenStateAndTime) {
  auto f = [](double, ConstStateView, StateView xdot) { xdot(0) = 1.0; };
  CvodeIntegrator cv(f, 0.0, Eigen::VectorXd::Zero(1));
  Rk4Integrator rk(f, 0.0, Eigen::VectorXd::Zero(1), 0.01);
  for (Integrator* integ : {static_cast<Integrator*>(&cv), static_cast<Integrator*>(&rk)}) {
    integ->advance_to(1.0);
    EXPECT_NEAR(integ->state()(0), 1.0, 1e-9);
    integ->reinit(Eigen::VectorXd::Constant(1, 10.0));
    EXPECT_DOUBLE_EQ(integ->time(), 1.0);
    integ->advance_to(2.0);
    EXPECT_NEAR(integ->state()(0), 11.0, 1e-9);
    integ->reinit(5.0, Eigen::VectorXd::Zero(1));
    integ->advance_to(5.5);
    EXPECT_NEAR(integ->state()(0), 0.5, 1e-9);
    EXPECT_THROW(integ->advance_to(5.0), InvalidParameter);
    EXPECT_THROW(integ->reinit(Eigen::VectorXd::Zero(2)), InvalidParameter);
  }
}

TEST(DynamicsIntegrators, CallbackExceptionsCrossCvodeUnchanged) {
  struct ModelFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  auto f = [](double t, ConstStateView, StateView xdot) {
    if (t > 0.5) throw ModelFailure("table lookup out of range");
    xdot(0) = 1.0;
  };
  CvodeIntegrator cv(f, 0.0, Eigen::VectorXd::Zero(1));
  EXPECT_THROW(cv.advance_to(1.0), ModelFailure);
}

TEST(DynamicsIntegrators, CvodeFailureIsATypedErrorNamingTheFunction) {
  auto blow_up = [](double, ConstStateView x, StateView xdot) { xdot(0) = x(0) * x(0); };
  CvodeOptions opt;
  opt.max_steps_per_call = 50;
  CvodeIntegrator cv(blow_up, 0.0, Eigen::VectorXd::Constant(1, 1.0), opt);
  try {
    cv.advance_to(2.0);  // x = 1/(1 - t) is singular at t = 1
    FAIL();
  } catch (const IntegratorError& e) {
    EXPECT_NE(std::string(e.what()).find("CVode"), std::string::npos) << e.what();
  }
}

TEST(DynamicsIntegrators, RejectsBadOptions) {
  CvodeOptions opt;
  opt.relative_tolerance = -1.0;
  EXPECT_THROW(CvodeIntegrator(oscillator, 0.0, Eigen::Vector2d(1, 0), opt), InvalidParameter);
  EXPECT_THROW(Rk4Integrator(oscillator, 0.0, Eigen::Vector2d(1, 0), 0.0), InvalidParameter);
  EXPECT_THROW(Rk4Integrator(Derivative{}, 0.0, Eigen::Vector2d(1, 0), 0.01), InvalidParameter);
}

}  // namespace
}  // namespace vdt::dynamics
