#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "vdt/propulsion/errors.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace vdt::propulsion {
namespace {

using State = std::array<double, PropulsionSystem::kStates>;
constexpr double kHalfPi = std::numbers::pi / 2;

State spinning(const PropulsionSystem& sys, std::array<double, 4> omega, double tilt) {
  State x = sys.initialState(0.9, tilt);
  for (int i = 0; i < 4; ++i) x[static_cast<std::size_t>(PropulsionSystem::omegaIndex(i))] = omega[i];
  return x;
}

// Throttle that holds each rotor at its current speed (omega_dot = 0) for the present bus voltage.
PropulsionInputs holding(const PropulsionSystem& sys, const State& x, PropulsionInputs in) {
  State xdot{};
  PropulsionOutputs out;
  sys.derivatives(x, in, xdot, out);
  for (int i = 0; i < 4; ++i) {
    in.throttle[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(PropulsionSystem::omegaIndex(i))] /
                                               (sys.motor().speedConstant() * out.battery.terminal_v);
  }
  return in;
}

PropulsionOutputs evaluate(const PropulsionSystem& sys, const State& x, const PropulsionInputs& in,
                           State* xdot_out = nullptr) {
  State xdot{};
  PropulsionOutputs out;
  sys.derivatives(x, in, xdot, out);
  if (xdot_out != nullptr) *xdot_out = xdot;
  return out;
}

TEST(PropulsionSystem, SymmetricHoverHasZeroNetYaw) {
  const PropulsionSystem sys;
  const State x = spinning(sys, {730.0, 730.0, 730.0, 730.0}, kHalfPi);
  const PropulsionInputs in = holding(sys, x, PropulsionInputs{});
  State xdot{};
  const PropulsionOutputs out = evaluate(sys, x, in, &xdot);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(xdot[static_cast<std::size_t>(PropulsionSystem::omegaIndex(i))], 0.0, 1e-9);
  // Each rotor does react: the cancellation is between spin directions, not absence of torque.
  EXPECT_GT(std::abs(out.rotors[0].reaction_moment_body.z()), 0.3);
  EXPECT_NEAR(out.moment_body.z(), 0.0, 1e-12);
  EXPECT_NEAR(out.force_body.x(), 0.0, 1e-12);
  EXPECT_NEAR(out.force_body.y(), 0.0, 1e-12);
  EXPECT_NEAR(out.force_body.z(), -4.0 * out.rotors[0].thrust_n, 1e-9);
  EXPECT_NEAR(out.moment_body.x(), 0.0, 1e-12);  // lateral symmetry
}

TEST(PropulsionSystem, DifferentialSpeedProducesYawWithPredictedSign) {
  const PropulsionSystem sys;
  // Counter-clockwise rotors (front right, rear left) faster: their reaction yaws nose-right.
  std::array<double, 4> w{700.0, 700.0, 700.0, 700.0};
  w[kFrontRight] = w[kRearLeft] = 760.0;
  State x = spinning(sys, w, kHalfPi);
  PropulsionOutputs out = evaluate(sys, x, holding(sys, x, PropulsionInputs{}));
  EXPECT_GT(out.moment_body.z(), 0.05);
  const double q_ccw = out.rotors[kFrontRight].torque_nm;
  const double q_cw = out.rotors[kFrontLeft].torque_nm;
  EXPECT_NEAR(out.moment_body.z(), 2.0 * (q_ccw - q_cw), 1e-9);
  w = {700.0, 700.0, 760.0, 760.0};  // clockwise pair faster
  x = spinning(sys, w, kHalfPi);
  out = evaluate(sys, x, holding(sys, x, PropulsionInputs{}));
  EXPECT_LT(out.moment_body.z(), -0.05);
}

TEST(PropulsionSystem, SpinUpKicksTheAirframeTheOtherWay) {
  const PropulsionSystem sys;
  const State x = spinning(sys, {0.0, 0.0, 0.0, 0.0}, kHalfPi);
  PropulsionInputs in;
  in.throttle[kFrontRight] = 0.8;  // CCW rotor accelerating from rest
  State xdot{};
  const PropulsionOutputs out = evaluate(sys, x, in, &xdot);
  const double omega_dot = xdot[PropulsionSystem::omegaIndex(kFrontRight)];
  EXPECT_GT(omega_dot, 0.0);
  EXPECT_NEAR(out.moment_body.z(), sys.params().propeller.rotor_inertia_kgm2 * omega_dot, 1e-9);
}

TEST(PropulsionSystem, ThrustAxesFollowTilt) {
  const PropulsionSystem sys;
  const std::array<double, 4> w{700.0, 700.0, 700.0, 700.0};
  PropulsionOutputs out = evaluate(sys, spinning(sys, w, 0.0), PropulsionInputs{});
  EXPECT_TRUE(out.rotors[kFrontLeft].axis.isApprox(Eigen::Vector3d::UnitX(), 1e-15));
  EXPECT_TRUE(out.rotors[kFrontRight].axis.isApprox(Eigen::Vector3d::UnitX(), 1e-15));
  EXPECT_TRUE(out.rotors[kRearLeft].axis.isApprox(-Eigen::Vector3d::UnitZ(), 1e-15));
  out = evaluate(sys, spinning(sys, w, std::numbers::pi / 6), PropulsionInputs{});
  EXPECT_NEAR(out.rotors[kFrontLeft].axis.x(), std::cos(std::numbers::pi / 6), 1e-15);
  EXPECT_NEAR(out.rotors[kFrontLeft].axis.z(), -0.5, 1e-15);
  // Total force and moment are the sums of the per-rotor contributions about the CG.
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const auto& r = out.rotors[static_cast<std::size_t>(i)];
    f += r.thrust_n * r.axis;
    m += sys.params().rotors[static_cast<std::size_t>(i)].position_m.cross(r.thrust_n * r.axis) +
         r.reaction_moment_body + r.gyroscopic_moment_body;
  }
  EXPECT_TRUE(out.force_body.isApprox(f, 1e-12));
  EXPECT_TRUE(out.moment_body.isApprox(m, 1e-12));
}

TEST(PropulsionSystem, InflowIsLocalVelocityAlongAxisIncludingRotation) {
  const PropulsionSystem sys;
  const State x = spinning(sys, {700.0, 700.0, 700.0, 700.0}, 0.0);  // front rotors forward
  PropulsionInputs in;
  in.air_velocity_body = {20.0, 1.0, -2.0};
  in.body_rate = {0.0, 0.0, 0.5};  // yawing right: right rotor moves back, left forward
  const PropulsionOutputs out = evaluate(sys, x, in);
  const double y = 0.45;
  EXPECT_NEAR(out.rotors[kFrontRight].inflow_mps, 20.0 - 0.5 * y, 1e-12);
  EXPECT_NEAR(out.rotors[kFrontLeft].inflow_mps, 20.0 + 0.5 * y, 1e-12);
  // Rear rotors lift upwards (-z); moving up relative to the air is axial inflow.
  EXPECT_NEAR(out.rotors[kRearLeft].inflow_mps, 2.0, 1e-12);
  EXPECT_GT(out.rotors[kFrontRight].thrust_n, out.rotors[kFrontLeft].thrust_n);  // less inflow
  // Roll rate moves the right rear rotor down (z grows with p * y), i.e. descent into the disc.
  PropulsionInputs roll;
  roll.body_rate = {1.0, 0.0, 0.0};
  const PropulsionOutputs r = evaluate(sys, x, roll);
  EXPECT_NEAR(r.rotors[kRearRight].inflow_mps, -(1.0 * y), 1e-12);
  EXPECT_NEAR(r.rotors[kRearLeft].inflow_mps, +(1.0 * y), 1e-12);
}

TEST(PropulsionSystem, GyroscopicMomentIsMinusRateOfRotorAngularMomentum) {
  const PropulsionSystem sys;
  const double j = sys.params().propeller.rotor_inertia_kgm2;
  const double omega = 800.0;
  // Only the front-left (clockwise, tilting) rotor spins; tilting forward at the rate limit.
  State x = spinning(sys, {0.0, 0.0, omega, 0.0}, 1.0);
  PropulsionInputs in;
  in.tilt_command_rad = {0.0, 1.0};
  in.body_rate = {0.2, -0.3, 0.1};
  in = holding(sys, x, in);
  in.throttle = {0.0, 0.0, in.throttle[kFrontLeft], 0.0};
  State xdot{};
  const PropulsionOutputs out = evaluate(sys, x, in, &xdot);
  const double tilt_rate = xdot[PropulsionSystem::tiltIndex(kTiltLeft)];
  ASSERT_LT(tilt_rate, 0.0);
  // Angular momentum of the rotor in body axes, h = J sigma omega a(tilt), differentiated
  // numerically along the tilt motion; the airframe feels -(dh/dt + body_rate x h).
  const RotorGeometry& g = sys.params().rotors[kFrontLeft];
  const auto h = [&](double tilt) { return Eigen::Vector3d(j * -1.0 * omega * g.axis(tilt)); };
  const double dt = 1e-6;
  const Eigen::Vector3d hdot = (h(1.0 + tilt_rate * dt) - h(1.0 - tilt_rate * dt)) / (2 * dt);
  const Eigen::Vector3d expected = -hdot - in.body_rate.cross(h(1.0));
  EXPECT_TRUE(out.rotors[kFrontLeft].gyroscopic_moment_body.isApprox(expected, 1e-6))
      << out.rotors[kFrontLeft].gyroscopic_moment_body.transpose() << " vs " << expected.transpose();
  // Pitching up with a clockwise (h down) lifting rotor rolls the airframe left.
  State hover = spinning(sys, {0.0, 0.0, omega, 0.0}, kHalfPi);
  PropulsionInputs pitch;
  pitch.tilt_command_rad = {kHalfPi, kHalfPi};
  pitch.body_rate = {0.0, 0.5, 0.0};
  const PropulsionOutputs p = evaluate(sys, hover, pitch);
  EXPECT_NEAR(p.rotors[kFrontLeft].gyroscopic_moment_body.x(), -0.5 * j * omega, 1e-12);
}

TEST(PropulsionSystem, OppositeSpinsCancelGyroscopicMomentsAtEqualSpeed) {
  const PropulsionSystem sys;
  const State x = spinning(sys, {750.0, 750.0, 750.0, 750.0}, kHalfPi);
  PropulsionInputs in;
  in.tilt_command_rad = {kHalfPi, kHalfPi};
  in.body_rate = {0.4, -0.7, 0.3};
  const PropulsionOutputs out = evaluate(sys, x, in);
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  for (const auto& r : out.rotors) gyro += r.gyroscopic_moment_body;
  EXPECT_LT(gyro.norm(), 1e-12);
  EXPECT_GT(out.rotors[0].gyroscopic_moment_body.norm(), 0.1);
}

TEST(PropulsionSystem, RejectsNonFiniteInputs) {
  const PropulsionSystem sys;
  const State x = sys.initialState(1.0, kHalfPi);
  State xdot{};
  PropulsionOutputs out;
  PropulsionInputs in;
  in.throttle[2] = std::nan("");
  EXPECT_THROW(sys.derivatives(x, in, xdot, out), InputError);
  PropulsionInputs rho;
  rho.air_density_kgm3 = -1.0;
  try {
    sys.derivatives(x, rho, xdot, out);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.input(), "air_density_kgm3");
    EXPECT_EQ(e.value(), -1.0);
  }
}

}  // namespace
}  // namespace vdt::propulsion
