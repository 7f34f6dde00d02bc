// Frame stepping of the Simulator: CVODE interpolating across held frames gives the same trajectory as a stop
// at every frame end (and as fine RK4), a command change still takes effect exactly at its frame, and the
// atmosphere follows the altitude continuously.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vdt/dynamics/atmosphere.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/simulator.hpp"

namespace {

using namespace vdt;

const std::shared_ptr<const aero::AeroDb>& db() {
  static const auto instance = vehicle::load_default_kp2_aerodb();
  return instance;
}

// A gliding state, 200 m up, 20 m/s, rotors stopped, cruise tilt: aero loads only, no gear.
Eigen::VectorXd glide_state(const vehicle::Kp2Model& model) {
  dynamics::RigidBodyState body;
  body.position_ned = Eigen::Vector3d(0.0, 0.0, -200.0);
  body.attitude = dynamics::quaternion_from_euler(0.0, 0.02, 0.0);
  body.velocity_body = Eigen::Vector3d(20.0, 0.0, 0.5);
  return model.make_state(body, 0.8, 0.0);
}

struct Flight {
  Eigen::VectorXd state;
  long rhs = 0;
};

// 5 s of 20 ms frames; the elevator steps at frame `step_frame` (never if < 0).
Flight fly(const vehicle::SimulatorOptions& options, int step_frame) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  vehicle::Simulator sim(model, glide_state(model), options);
  vehicle::Kp2Inputs in;
  in.tilt_rad = {0.0, 0.0};
  sim.set_inputs(in);
  for (int f = 0; f < 250; ++f) {
    if (f == step_frame) {
      in.elevator_rad = -0.05;
      sim.set_inputs(in);
    }
    sim.step(0.02);
    EXPECT_NEAR(sim.time(), 0.02 * (f + 1), 1e-9);
  }
  return {Eigen::VectorXd(sim.state()), sim.rhs_evaluations()};
}

vehicle::SimulatorOptions cvode(bool interpolate) {
  vehicle::SimulatorOptions o;
  o.interpolate_held_frames = interpolate;
  return o;
}

vehicle::SimulatorOptions rk4_reference() {
  vehicle::SimulatorOptions o;
  o.integrator = vehicle::IntegratorKind::kRk4;
  o.rk4_step_s = 0.5e-3;
  return o;
}

TEST(VehicleFrames, InterpolatingHeldFramesMatchesStoppingAtEveryFrame) {
  const Flight held = fly(cvode(true), -1), stopped = fly(cvode(false), -1), rk4 = fly(rk4_reference(), -1);
  // 100 m of flight: tolerance-level differences only (rtol 1e-6).
  EXPECT_LT((held.state.head<3>() - stopped.state.head<3>()).norm(), 1e-3);
  EXPECT_LT((held.state.head<3>() - rk4.state.head<3>()).norm(), 1e-3);
  EXPECT_LT((held.state.segment<4>(6) - rk4.state.segment<4>(6)).norm(), 1e-5);
  // The point of interpolating: CVODE is no longer cut to 20 ms steps.
  EXPECT_LT(held.rhs, stopped.rhs);
}

TEST(VehicleFrames, ACommandChangeTakesEffectAtItsFrameBoundary) {
  const Flight held = fly(cvode(true), 100), stopped = fly(cvode(false), 100),
               rk4 = fly(rk4_reference(), 100);
  const Flight unchanged = fly(cvode(true), -1);
  // The elevator step changes the path by metres; both CVODE policies see it at t = 2 s exactly.
  EXPECT_GT((held.state.head<3>() - unchanged.state.head<3>()).norm(), 0.5);
  EXPECT_LT((held.state.head<3>() - stopped.state.head<3>()).norm(), 1e-3);
  EXPECT_LT((held.state.head<3>() - rk4.state.head<3>()).norm(), 1e-3);
  // Seen a frame late, the step would move the end point by about V dt * (its pitch change): far more.
}

TEST(VehicleFrames, AtmosphereFollowsTheAltitudeToFirstOrder) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  vehicle::Simulator sim(model, glide_state(model));
  const dynamics::Atmosphere isa;
  const vehicle::Environment& env = sim.environment();
  const double z = -200.0;
  EXPECT_DOUBLE_EQ(env.reference_z_ned, z);
  EXPECT_DOUBLE_EQ(env.density_kgm3, isa.at_ned_z(z).density);
  // Lower (z larger) is denser; the expansion reproduces ISA 0.8 m away to the neglected curvature,
  // (dz / H)^2 / 2 ~ 5e-9 with the density scale height H ~ 8.5 km: far below rtol 1e-6.
  EXPECT_GT(env.density_gradient_kgm4, 0.0);
  EXPECT_NEAR(env.density_at(z + 0.8), isa.at_ned_z(z + 0.8).density, 1e-8 * env.density_kgm3);
  EXPECT_NEAR(env.speed_of_sound_at(z - 0.8), isa.at_ned_z(z - 0.8).speed_of_sound, 1e-8 * 340.0);
  // After a 100 m glide it has been re-expanded near the current altitude.
  vehicle::Kp2Inputs in;
  in.tilt_rad = {0.0, 0.0};
  sim.set_inputs(in);
  for (int f = 0; f < 250; ++f) sim.step(0.02);
  EXPECT_LE(std::fabs(sim.state()[2] - sim.environment().reference_z_ned), 1.0 + 1e-9);
  EXPECT_NEAR(sim.environment().density_at(sim.state()[2]), isa.at_ned_z(sim.state()[2]).density,
              1e-8 * env.density_kgm3);
}

}  // namespace
