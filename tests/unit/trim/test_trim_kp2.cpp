// Trim of the assembled KP-2: hover and airplane-mode cruise converge with residuals below 1e-6 and hold open
// loop; an impossible request is reported infeasible rather than "solved".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "vdt/dynamics/quaternion.hpp"
#include "vdt/trim/trim.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace {

using namespace vdt;
constexpr double kDeg = std::numbers::pi / 180.0;

const std::shared_ptr<const aero::AeroDb>& db() {
  static const auto instance = vehicle::load_default_kp2_aerodb();
  return instance;
}

trim::TrimRequest hover_request() {
  trim::TrimRequest r;
  r.airspeed_mps = 0.0;
  r.tilt_rad = std::numbers::pi / 2;
  r.state_of_charge =
      0.4;  // the flattest part of the OCV curve: least sag while the hold test drains the pack
  return r;
}

trim::TrimRequest cruise_request() {
  trim::TrimRequest r;
  r.airspeed_mps = 25.0;
  r.tilt_rad = 0.0;  // airplane mode
  r.state_of_charge = 0.4;
  return r;
}

void expect_trimmed(const trim::TrimResult& r) {
  ASSERT_TRUE(r.ok()) << trim::name(r.status) << ": " << r.reason;
  EXPECT_LT(r.residual, 1e-6);
  for (double a : r.accelerations) EXPECT_LT(std::fabs(a), 1e-6);
  for (double t : r.throttle) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 1.0);
  }
}

struct Drift {
  double position_m = 0.0;
  double attitude_rad = 0.0;
};

// Runs the trimmed state open loop (inputs held) and compares with the ideal trimmed trajectory.
Drift hold(const vehicle::Kp2Model& model, const trim::TrimResult& r, double seconds) {
  vehicle::Simulator sim(model, r.state);
  sim.set_inputs(r.inputs);
  const Eigen::Vector3d p0 = r.state.head<3>();
  const Eigen::Quaterniond q0 = dynamics::quaternion_from_array(r.state.data() + 6);
  const Eigen::Vector3d v_ned = q0.toRotationMatrix() * r.state.segment<3>(3);
  Drift d;
  while (sim.time() < seconds - 1e-9) {
    sim.step(0.02);
    const auto x = sim.state();
    const Eigen::Vector3d expected = p0 + v_ned * sim.time();
    d.position_m = std::max(d.position_m, (Eigen::Vector3d(x[0], x[1], x[2]) - expected).norm());
    const Eigen::Quaterniond q = dynamics::quaternion_from_array(x.data() + 6).normalized();
    d.attitude_rad = std::max(d.attitude_rad, q.angularDistance(q0));
  }
  return d;
}

TEST(TrimKp2, HoverConvergesAndHoldsOpenLoop) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  const trim::TrimResult r = trim::trim(model, hover_request());
  expect_trimmed(r);
  // Independent check: the four rotors carry the weight (the rigid body adds gravity; nothing else acts).
  double thrust = 0.0;
  for (double t : r.rotor_thrust_n) thrust += t;
  EXPECT_NEAR(thrust, model.params().mass_kg * dynamics::kStandardGravity, 1e-4);
  EXPECT_NEAR(r.pitch_rad, 0.0, 1e-3);
  // 10 s open loop. The battery drains at ~140 A, so the bus voltage and with it the thrust fall slowly
  // (about 2.5e-5 g/s of lost lift at SOC 0.4): the ideal drift from that alone is ~0.1 m. Hover has no aero
  // damping or speed stability, so any attitude error integrates; both bounds allow for that.
  const Drift d = hold(model, r, 10.0);
  std::printf("hover open-loop 10 s: position drift %.3g m, attitude drift %.3g deg\n", d.position_m,
              d.attitude_rad / kDeg);
  EXPECT_LT(d.position_m, 0.5);
  EXPECT_LT(d.attitude_rad, 1.0 * kDeg);
}

TEST(TrimKp2, CruiseConvergesAndHoldsOpenLoop) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  const trim::TrimResult r = trim::trim(model, cruise_request());
  expect_trimmed(r);
  EXPECT_EQ(r.tilt_rad[0], 0.0);
  EXPECT_GT(r.alpha_rad, -5.0 * kDeg);  // kp2.md: cruise needs CL ~0.355, i.e. alpha near zero
  EXPECT_LT(r.alpha_rad, 5.0 * kDeg);
  // 10 s at 25 m/s (250 m): the short period and phugoid are stable (10 % static margin); the spiral mode may
  // be weakly unstable, so the bound is on 250 m of flight, not on zero.
  const Drift d = hold(model, r, 10.0);
  std::printf("cruise open-loop 10 s: position drift %.3g m, attitude drift %.3g deg\n", d.position_m,
              d.attitude_rad / kDeg);
  EXPECT_LT(d.position_m, 0.5);
  EXPECT_LT(d.attitude_rad, 1.0 * kDeg);
}

TEST(TrimKp2, HoverAtThreeTimesTheMassIsInfeasible) {
  vehicle::Kp2Parameters heavy;
  heavy.mass_kg *= 3.0;
  heavy.inertia.ixx *= 3.0;
  heavy.inertia.iyy *= 3.0;
  heavy.inertia.izz *= 3.0;
  heavy.inertia.ixz *= 3.0;
  vehicle::Kp2Model model(heavy, db());
  const trim::TrimResult r = trim::trim(model, hover_request());
  EXPECT_EQ(r.status, trim::TrimStatus::kInfeasible) << r.reason;
  EXPECT_FALSE(r.ok());
  // What it returns is plainly not a trim: the closest point balances the forces only with rotor speeds the
  // sagging pack cannot command (the motor balance is violated).
  EXPECT_GT(std::max(r.residual, r.actuator_residual), 1e-3);
  EXPECT_NE(r.reason.find("throttle"), std::string::npos) << r.reason;  // it names the limit that binds
}

TEST(TrimKp2, TransitionSweepResidualsAreBelowTolerance) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  const auto results = trim::trim_sweep(model, {0.0, 5.0, 15.0, 20.0, 25.0}, trim::TrimRequest{});
  ASSERT_EQ(results.size(), 5u);
  for (const auto& r : results) {
    expect_trimmed(r);
    EXPECT_NEAR(r.tilt_rad[0], r.tilt_rad[1], 1e-9);
  }
  EXPECT_NEAR(results[0].tilt_rad[0], std::numbers::pi / 2, 1e-3);  // hover: thrust up
  // The rear rotors stop once the wing carries the weight.
  EXPECT_LT(results[4].throttle[propulsion::kRearLeft], 0.05);
  EXPECT_LT(results[4].bus_power_w, 0.5 * results[0].bus_power_w);
}

}  // namespace
