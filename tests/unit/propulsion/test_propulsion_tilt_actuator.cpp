#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rk4.hpp"
#include "vdt/propulsion/edge_units.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace vdt::propulsion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct TiltRun {
  double max_rate = 0.0;
  double time_to_within_0p1deg = -1.0;
  double final_position = 0.0;
  double min_position = 1e9;
  double max_position = -1e9;
};

TiltRun simulate(const RateLimitedActuator& act, double start, double command, double duration) {
  std::array<double, 1> x{start};
  const double dt = 1e-3;
  TiltRun run;
  const double target = act.clampCommand(command);
  for (int k = 0; k * dt < duration; ++k) {
    run.max_rate = std::max(run.max_rate, std::abs(act.derivative(x[0], command)));
    test::rk4Step(x, dt, [&](const std::array<double, 1>& s, std::array<double, 1>& d) {
      d[0] = act.derivative(s[0], command);
    });
    run.min_position = std::min(run.min_position, x[0]);
    run.max_position = std::max(run.max_position, x[0]);
    if (run.time_to_within_0p1deg < 0 && std::abs(x[0] - target) < 0.1 * kDeg) {
      run.time_to_within_0p1deg = (k + 1) * dt;
    }
  }
  run.final_position = x[0];
  return run;
}

TEST(PropulsionTiltActuator, FullTransitionRespectsRateLimitAndReachesTarget) {
  const RateLimitedActuator act(kp2TiltActuator(), "tilt");
  const TiltRun run = simulate(act, tiltFromDegrees(90.0), tiltFromDegrees(0.0), 10.0);
  EXPECT_LE(run.max_rate, 15.0 * kDeg + 1e-12);
  EXPECT_GE(run.max_rate, 15.0 * kDeg - 1e-12);  // the limit is what shapes a 90 deg move
  // 90 deg at 15 deg/s is 6 s; the last 1.5 deg (rate * tau) are the exponential tail.
  EXPECT_GT(run.time_to_within_0p1deg, 5.9);
  EXPECT_LT(run.time_to_within_0p1deg, 6.5);
  EXPECT_NEAR(run.final_position, 0.0, 1e-6);
  EXPECT_GE(run.min_position, -1e-12);
}

TEST(PropulsionTiltActuator, CommandsBeyondTheStopsAreHeldAtTheStops) {
  const RateLimitedActuator act(kp2TiltActuator(), "tilt");
  const TiltRun up = simulate(act, tiltFromDegrees(45.0), tiltFromDegrees(130.0), 8.0);
  EXPECT_LE(up.max_position, std::numbers::pi / 2 + 1e-9);
  EXPECT_NEAR(up.final_position, std::numbers::pi / 2, 1e-6);
  const TiltRun down = simulate(act, tiltFromDegrees(45.0), tiltFromDegrees(-40.0), 8.0);
  EXPECT_GE(down.min_position, -1e-9);
  EXPECT_NEAR(down.final_position, 0.0, 1e-6);
  // A state pushed numerically past a stop never moves further out.
  EXPECT_LE(act.derivative(std::numbers::pi / 2 + 1e-6, 3.0), 0.0);
}

TEST(PropulsionTiltActuator, SmallStepIsFirstOrderLag) {
  RateLimitedActuatorParams p = kp2TiltActuator();
  const RateLimitedActuator act(p, "tilt");
  // 1 deg step is below rate * tau = 1.5 deg, so the rate limit never binds.
  std::array<double, 1> x{tiltFromDegrees(30.0)};
  const double step = 1.0 * kDeg;
  const double cmd = x[0] + step;
  const double dt = 1e-4;
  const int steps = static_cast<int>(std::round(p.time_constant_s / dt));
  for (int k = 0; k < steps; ++k) {
    test::rk4Step(x, dt, [&](const std::array<double, 1>& s, std::array<double, 1>& d) {
      d[0] = act.derivative(s[0], cmd);
    });
  }
  EXPECT_NEAR((x[0] - (cmd - step)) / step, 1.0 - std::exp(-1.0), 1e-6);
}

TEST(PropulsionTiltActuator, SystemTiltsBothFrontRotorsIndependently) {
  const PropulsionSystem sys;
  auto x = sys.initialState(1.0, tiltFromDegrees(90.0));
  PropulsionInputs in;
  in.tilt_command_rad = {tiltFromDegrees(0.0), tiltFromDegrees(90.0)};
  std::array<double, PropulsionSystem::kStates> xdot{};
  PropulsionOutputs out;
  sys.derivatives(x, in, xdot, out);
  EXPECT_NEAR(xdot[PropulsionSystem::tiltIndex(kTiltLeft)], -15.0 * kDeg, 1e-12);
  EXPECT_EQ(xdot[PropulsionSystem::tiltIndex(kTiltRight)], 0.0);
}

TEST(PropulsionEdgeUnits, PwmAndTiltConversions) {
  EXPECT_EQ(throttleFromPwm(1000.0), 0.0);
  EXPECT_EQ(throttleFromPwm(2000.0), 1.0);
  EXPECT_NEAR(throttleFromPwm(1711.0), 0.711, 1e-12);
  EXPECT_EQ(throttleFromPwm(900.0), 0.0);
  EXPECT_EQ(throttleFromPwm(2200.0), 1.0);
  EXPECT_NEAR(pwmFromThrottle(throttleFromPwm(1234.0)), 1234.0, 1e-9);
  EXPECT_NEAR(tiltFromPx4(0.0), std::numbers::pi / 2, 1e-15);  // multicopter: rotors up
  EXPECT_NEAR(tiltFromPx4(1.0), 0.0, 1e-15);
  EXPECT_NEAR(tiltToPx4(tiltFromDegrees(30.0)), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(tiltToDegrees(tiltFromDegrees(37.5)), 37.5, 1e-12);
}

}  // namespace
}  // namespace vdt::propulsion
