// The assembled KP-2 model: rest on the ground, the propulsion path against the wind-tunnel table, energy in
// a glide, the aero moment transfer to the CG and the simulator plumbing.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vdt/aero/body_loads.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/errors.hpp"
#include "vdt/vehicle/kp2_model.hpp"
#include "vdt/vehicle/simulator.hpp"
#include "vdt/vehicle/state_layout.hpp"

namespace {

using namespace vdt;
using vehicle::Kp2Model;
using vehicle::layout::kSize;
using State = Eigen::Matrix<double, kSize, 1>;

const std::shared_ptr<const aero::AeroDb>& db() {
  static const auto instance = vehicle::load_default_kp2_aerodb();
  return instance;
}

State derivative(const Kp2Model& m, const State& x, const vehicle::Kp2Inputs& in, vehicle::Kp2Outputs& out,
                 const vehicle::Environment& env = {}) {
  State xdot;
  m.derivative(Kp2Model::ConstState(x.data(), kSize), in, env, Kp2Model::State(xdot.data(), kSize), out);
  return xdot;
}

TEST(VehicleModel, AtRestOnTheGroundWithRotorsOffStaysAtRest) {
  Kp2Model model(vehicle::Kp2Parameters{}, db());
  const Eigen::VectorXd x0 = model.make_state(model.resting_on_ground(0.0), 0.9, std::numbers::pi / 2);
  vehicle::Simulator sim(model, x0);  // CVODE, ground step limit
  vehicle::Kp2Inputs in;              // throttles zero
  sim.set_inputs(in);
  for (int i = 0; i < 1000; ++i) sim.step(0.01);  // 10 s
  const auto x = sim.state();
  const Eigen::Vector3d v(x[3], x[4], x[5]), w(x[10], x[11], x[12]);
  // Started at the even static deflection, so nothing should move beyond integration noise.
  EXPECT_LT(v.norm(), 1e-6);
  EXPECT_LT(w.norm(), 1e-6);
  EXPECT_LT((Eigen::Vector3d(x[0], x[1], x[2]) - x0.head<3>()).norm(), 1e-5);
  const auto& out = sim.outputs();
  EXPECT_EQ(out.contact.points_in_contact, 4);
  EXPECT_NEAR(out.contact.normal_force, model.params().mass_kg * dynamics::kStandardGravity, 1e-3);
  for (const auto& r : out.propulsion.rotors) EXPECT_EQ(r.thrust_n, 0.0);
  EXPECT_LT(out.aero_force_body.norm(), 1e-9);
}

TEST(VehicleModel, WindTunnelPointsThroughTheFullPropulsionPath) {
  // The table holds at the reference voltage: give the pack no resistance and a full charge so the bus sits
  // at 16.8 V, then fly the vehicle in cruise tilt at each table inflow with the rotors at full-throttle
  // speed.
  vehicle::Kp2Parameters p;
  p.propulsion.battery.cell_r0_ohm = 1e-12;
  p.propulsion.battery.cell_r1_ohm = 1e-12;
  Kp2Model model(p, db());
  const double inflow[] = {0.0, 5.0, 10.0, 15.0, 20.0};
  const double table[] = {67.3, 65.5, 60.9, 55.3, 48.8};
  const double omega_ref = model.propulsion().propeller().referenceOmega();
  for (int k = 0; k < 5; ++k) {
    dynamics::RigidBodyState body;
    body.position_ned.z() = -100.0;
    body.velocity_body.x() = inflow[k];
    State x = model.make_state(body, 1.0, 0.0);
    for (int i = 0; i < 4; ++i) x[vehicle::layout::omega(i)] = omega_ref;
    vehicle::Kp2Inputs in;
    in.throttle = {1.0, 1.0, 1.0, 1.0};
    in.tilt_rad = {0.0, 0.0};
    vehicle::Environment env;  // ISA sea-level density: the table's assumed density
    vehicle::Kp2Outputs out;
    const State xdot = derivative(model, x, in, out, env);
    for (int i : {propulsion::kFrontLeft, propulsion::kFrontRight}) {
      const auto& r = out.propulsion.rotors[static_cast<std::size_t>(i)];
      EXPECT_NEAR(r.inflow_mps, inflow[k], 1e-12);
      EXPECT_NEAR(r.thrust_n, table[k], 1e-3 * table[k]) << "inflow " << inflow[k];
      // Full throttle at 16.8 V commands exactly the reference speed: the rotors are in equilibrium.
      EXPECT_NEAR(xdot[vehicle::layout::omega(i)] * 0.05 / omega_ref, 0.0, 1e-3);
      EXPECT_NEAR(r.force_body.x(), table[k], 1e-3 * table[k]);
    }
  }
}

TEST(VehicleModel, GlideCreatesNoEnergy) {
  Kp2Model model(vehicle::Kp2Parameters{}, db());
  dynamics::RigidBodyState body;
  body.position_ned.z() = -300.0;
  body.velocity_body = Eigen::Vector3d(22.0, 0.5, 1.0);
  body.rate_body = Eigen::Vector3d(0.05, -0.02, 0.03);
  body.attitude = dynamics::quaternion_from_euler(0.05, -0.05, 0.0);
  const Eigen::VectorXd x0 = model.make_state(body, 0.8, 0.0);
  vehicle::SimulatorOptions opt;
  opt.relative_tolerance = 1e-9;
  vehicle::Simulator sim(model, x0, opt);
  vehicle::Kp2Inputs in;
  in.throttle = {0.0, 0.0, 0.0, 0.0};
  in.tilt_rad = {0.0, 0.0};
  in.elevator_rad = -0.03;
  sim.set_inputs(in);
  const auto& mp = model.rigid_body().mass_properties();
  auto energy = [&](dynamics::ConstStateView x) {
    const Eigen::Vector3d v(x[3], x[4], x[5]), w(x[10], x[11], x[12]);
    return 0.5 * mp.mass() * v.squaredNorm() + 0.5 * w.dot(mp.inertia() * w) -
           mp.mass() * dynamics::kStandardGravity * x[2];
  };
  double e_prev = energy(sim.state());
  const double e0 = e_prev;
  for (int i = 0; i < 1000; ++i) {  // 20 s
    sim.step(0.02);
    const auto& out = sim.outputs();
    // Instantaneous aerodynamic power in still air: force on the CG velocity plus moment on the rate.
    const Eigen::Vector3d v(sim.state()[3], sim.state()[4], sim.state()[5]);
    const Eigen::Vector3d w(sim.state()[10], sim.state()[11], sim.state()[12]);
    const double p_aero = out.aero_force_body.dot(v) + out.aero_moment_body.dot(w);
    ASSERT_LE(p_aero, 1e-9) << "t = " << sim.time();
    const double e = energy(sim.state());
    ASSERT_LE(e, e_prev + 1e-6 * std::fabs(e0)) << "t = " << sim.time();
    e_prev = e;
  }
  EXPECT_LT(e_prev, e0);  // it did glide (and lose energy to drag)
}

TEST(VehicleModel, AeroMomentIsTransferredFromTheReferencePointToTheCg) {
  vehicle::Kp2Parameters shifted;
  shifted.cg_offset_m = Eigen::Vector3d(0.03, 0.0, 0.02);
  Kp2Model a(vehicle::Kp2Parameters{}, db()), b(shifted, db());
  dynamics::RigidBodyState body;
  body.position_ned.z() = -100.0;
  body.velocity_body = Eigen::Vector3d(25.0, 1.0, 2.0);
  const State x = a.make_state(body, 0.8, 0.0);
  vehicle::Kp2Inputs in;
  in.throttle = {0.0, 0.0, 0.0, 0.0};
  vehicle::Kp2Outputs oa, ob;
  derivative(a, x, in, oa);
  derivative(b, x, in, ob);
  ASSERT_GT(oa.aero_force_body.norm(), 10.0);
  EXPECT_NEAR((oa.aero_force_body - ob.aero_force_body).norm(), 0.0, 1e-12);
  // M_b = M_a + (r_ref - r_b) x F - (r_ref - r_a) x F = -offset x F
  const Eigen::Vector3d expected = oa.aero_moment_body - shifted.cg_offset_m.cross(oa.aero_force_body);
  EXPECT_NEAR((ob.aero_moment_body - expected).norm(), 0.0, 1e-9);
  // And the design-CG model moves the database moment by the kp2.md reference-point offset.
  const aero::BodyLoads ref =
      aero::body_loads(oa.coefficients, oa.alpha_rad, oa.beta_rad, oa.dynamic_pressure_pa, db()->reference());
  const Eigen::Vector3d arp(0.05, 0.0, -0.10);
  EXPECT_NEAR((oa.aero_moment_body - (ref.moment_Nm + arp.cross(ref.force_N))).norm(), 0.0, 1e-9);
}

TEST(VehicleModel, WindIsAirRelative) {
  // Flying at 20 m/s north into a 20 m/s north wind is hovering in still air as far as aero and rotors know.
  Kp2Model model(vehicle::Kp2Parameters{}, db());
  dynamics::RigidBodyState body;
  body.position_ned.z() = -100.0;
  body.velocity_body.x() = 20.0;
  const State x = model.make_state(body, 0.8, 0.0);
  vehicle::Kp2Inputs in;
  in.throttle = {0.5, 0.5, 0.5, 0.5};
  vehicle::Environment env;
  env.wind_ned_mps = Eigen::Vector3d(20.0, 0.0, 0.0);
  vehicle::Kp2Outputs out;
  derivative(model, x, in, out, env);
  EXPECT_NEAR(out.airspeed_mps, 0.0, 1e-12);
  EXPECT_LT(out.aero_force_body.norm(), 1e-12);
  env.wind_ned_mps.setZero();
  derivative(model, x, in, out, env);
  EXPECT_NEAR(out.airspeed_mps, 20.0, 1e-12);
  EXPECT_TRUE(out.aero_flags.ok());
}

TEST(VehicleModel, RejectsANullDatabaseAndBadStates) {
  EXPECT_THROW(Kp2Model(vehicle::Kp2Parameters{}, nullptr), vehicle::VehicleParameterError);
  Kp2Model model(vehicle::Kp2Parameters{}, db());
  EXPECT_THROW(vehicle::Simulator(model, Eigen::VectorXd::Zero(13)), vehicle::VehicleParameterError);
}

TEST(VehicleModel, Rk4AndCvodeAgreeOnAShortFlight) {
  Kp2Model model(vehicle::Kp2Parameters{}, db());
  dynamics::RigidBodyState body;
  body.position_ned.z() = -100.0;
  body.velocity_body.x() = 24.0;
  const Eigen::VectorXd x0 = model.make_state(body, 0.8, 0.0);
  vehicle::SimulatorOptions rk;
  rk.integrator = vehicle::IntegratorKind::kRk4;
  rk.rk4_step_s = 0.001;
  vehicle::Simulator a(model, x0), b(model, x0, rk);
  vehicle::Kp2Inputs in;
  in.throttle = {0.6, 0.0, 0.6, 0.0};
  in.tilt_rad = {0.0, 0.0};
  a.set_inputs(in);
  b.set_inputs(in);
  for (int i = 0; i < 100; ++i) {  // 2 s
    a.step(0.02);
    b.step(0.02);
  }
  EXPECT_LT((a.state().head<3>() - b.state().head<3>()).norm(), 1e-3);
  EXPECT_GT(a.state()[0], 40.0);
}

}  // namespace

// The roll a deflection makes follows from where the two reported surfaces are, by lift alone: a trailing edge
// down adds lift on its wing. With the left wing at y < 0 and the right at y > 0 (FRD), lift increments dL
// give a rolling moment Mx = sum(-y dL) ~ (dL_left - dL_right), so its sign is that of (left - right) surface
// position. The model (mixer, servos, AeroDB) must agree with that, and a positive equivalent aileron must be
// the right surface's trailing edge down (docs/AERODB.md, VehicleState.actuators.aileron_rad).
TEST(VehicleModel, AileronRollFollowsTheReportedSurfacesByLiftAlone) {
  Kp2Model model(vehicle::Kp2Parameters{}, db());
  dynamics::RigidBodyState body;
  body.position_ned.z() = -100.0;
  body.velocity_body.x() = 20.0;
  const State level = model.make_state(body, 0.8, 0.0);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const int left = vehicle::layout::surface(propulsion::ControlSurfaceSystem::kAileronLeft);
  const int right = vehicle::layout::surface(propulsion::ControlSurfaceSystem::kAileronRight);
  auto roll_moment_after = [&](double aileron_rad, State& x) {
    vehicle::Kp2Inputs in;
    in.throttle = {0.0, 0.0, 0.0, 0.0};
    in.tilt_rad = {0.0, 0.0};
    in.aileron_rad = aileron_rad;
    x = level;
    vehicle::Kp2Outputs out;
    // Let the servos reach the command, body frozen: only the surface states are advanced.
    for (int k = 0; k < 2000; ++k) {
      const State xdot = derivative(model, x, in, out);
      for (int i = 0; i < propulsion::ControlSurfaceSystem::kStates; ++i) {
        x[vehicle::layout::kSurfaces + i] += 1e-3 * xdot[vehicle::layout::kSurfaces + i];
      }
    }
    derivative(model, x, in, out);
    return out;
  };
  State x0, x;
  const vehicle::Kp2Outputs neutral = roll_moment_after(0.0, x0);
  for (double command_deg : {5.0, -5.0}) {
    const vehicle::Kp2Outputs out = roll_moment_after(command_deg * kDeg, x);
    const double left_te_down = x[left], right_te_down = x[right];
    ASSERT_NEAR(std::fabs(left_te_down), 5.0 * kDeg, 1e-3) << command_deg;
    ASSERT_NEAR(left_te_down, -right_te_down, 1e-9) << command_deg;
    const double by_lift = left_te_down - right_te_down;  // > 0: right wing down (positive roll)
    const double d_cl = out.coefficients.Cl - neutral.coefficients.Cl;
    const double d_mx = out.aero_moment_body.x() - neutral.aero_moment_body.x();
    EXPECT_GT(d_cl * by_lift, 0.0) << command_deg << " deg: dCl " << d_cl << ", left " << left_te_down
                                   << ", right " << right_te_down;
    EXPECT_GT(d_mx * by_lift, 0.0) << command_deg;
    EXPECT_GT(std::fabs(d_cl), 0.005) << command_deg;  // a real moment, not noise (-0.0146 at 20 m/s, 5 deg)
    // The equivalent the model reports is docs/AERODB.md's (right - left) / 2, which is the command.
    EXPECT_NEAR(out.surfaces.equivalent.aileron_rad, 0.5 * (right_te_down - left_te_down), 1e-12);
    EXPECT_NEAR(out.surfaces.equivalent.aileron_rad, command_deg * kDeg, 1e-3);
  }
  // +5 deg: right trailing edge down, left wing down (Cl < 0), as the VehicleState field documents.
  roll_moment_after(5.0 * kDeg, x);
  EXPECT_GT(x[right], 0.0);
  EXPECT_LT(x[left], 0.0);
}
