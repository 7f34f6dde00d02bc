// The cascade stages one by one: allocation against the propulsion model, desaturation priorities, the
// geometric helpers, the attitude law's signs, the VTOL schedule and the land detector.
#include <gtest/gtest.h>

#include <numbers>

#include "vdt/control/allocator.hpp"
#include "vdt/control/attitude_control.hpp"
#include "vdt/control/control_math.hpp"
#include "vdt/control/land_detector.hpp"
#include "vdt/control/position_control.hpp"
#include "vdt/control/thrust_control.hpp"
#include "vdt/control/vtol_transition.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;
constexpr double kPi = std::numbers::pi;

// Forces and moments the propulsion model makes with the allocator's throttles, rotors at their steady speed.
Eigen::Matrix<double, 6, 1> propulsion_loads(const propulsion::PropulsionSystem& ps, const vehicle::Kp2Inputs& in,
                                             double bus_v) {
  auto x = ps.initialState(0.8, in.tilt_rad[0]);
  for (int i = 0; i < 4; ++i) {
    x[static_cast<std::size_t>(propulsion::PropulsionSystem::omegaIndex(i))] =
        ps.motor().speedCommand(in.throttle[static_cast<std::size_t>(i)], bus_v);
  }
  propulsion::PropulsionInputs pin;
  pin.throttle = in.throttle;
  pin.tilt_command_rad = in.tilt_rad;
  std::array<double, propulsion::PropulsionSystem::kStates> xdot{};
  propulsion::PropulsionOutputs out;
  ps.derivatives(x, pin, xdot, out);
  // Steady rotors: the thrust moment and the shaft reaction (the spin-up term J omega_dot is left out because
  // the model's speed command uses its own sagging pack voltage, and a steady rotor has none).
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& g = ps.params().rotors[i];
    const auto& ro = out.rotors[i];
    moment += g.position_m.cross(ro.force_body) - propulsion::spinSign(g.spin) * ro.torque_nm * ro.axis;
  }
  Eigen::Matrix<double, 6, 1> r;
  r << moment, out.force_body;
  return r;
}

TEST(ControlAllocation, HoverDemandIsMetByThePropulsionModel) {
  const propulsion::PropulsionParams pp{};
  const ControlAllocator alloc(AllocatorParams{}, pp);
  const propulsion::PropulsionSystem ps(pp);
  VehicleState s;
  s.battery_voltage_v = 16.8;  // the allocator's voltage and the model's: no sag in this comparison
  AllocationRequest r;
  r.torque_nm = Eigen::Vector3d(2.0, -3.0, 0.8);
  r.force_z_n = -116.0;
  const AllocationResult a = alloc.allocate(r, s);
  EXPECT_TRUE(a.achieved.isApprox(a.demanded, 1e-9)) << a.achieved.transpose();
  const auto loads = propulsion_loads(ps, a.inputs, 16.8);
  EXPECT_NEAR(loads[5], -116.0, 0.5);
  EXPECT_NEAR(loads[0], 2.0, 0.05);
  EXPECT_NEAR(loads[1], -3.0, 0.05);
  EXPECT_NEAR(loads[2], 0.8, 0.05);
  EXPECT_NEAR(loads[3], 0.0, 1e-9);
}

TEST(ControlAllocation, TiltedRotorsGiveForwardForceAndTheColumnsFollowTheTilt) {
  const propulsion::PropulsionParams pp{};
  const ControlAllocator alloc(AllocatorParams{}, pp);
  const Effectiveness hover = alloc.effectiveness({kPi / 2, kPi / 2}, 0.0);
  const Effectiveness cruise = alloc.effectiveness({0.0, 0.0}, 383.0);
  const double tmax = alloc.max_static_thrust_n();
  EXPECT_NEAR(hover(3, propulsion::kFrontRight), 0.0, 1e-9);
  EXPECT_NEAR(hover(4, propulsion::kFrontRight), -tmax, 1e-9);
  EXPECT_NEAR(cruise(3, propulsion::kFrontRight), tmax, 1e-9);
  EXPECT_NEAR(cruise(4, propulsion::kRearLeft), -tmax, 1e-9);  // the rear rotors never tilt
  // Roll: the right rotors lift on the right (+y): right-wing-up, a negative roll moment.
  EXPECT_LT(hover(0, propulsion::kFrontRight), 0.0);
  EXPECT_GT(hover(0, propulsion::kFrontLeft), 0.0);
  // Yaw from the reaction torque: a CCW lifting rotor (FR) yaws the nose right.
  EXPECT_GT(hover(2, propulsion::kFrontRight), 0.0);
  EXPECT_NEAR(hover(2, propulsion::kFrontRight), tmax * alloc.reaction_torque_ratio_m(), 1e-9);
  // Surfaces only with dynamic pressure.
  EXPECT_EQ(hover.col(5).norm(), 0.0);
  EXPECT_LT(cruise(1, 5), 0.0);  // elevator TE down: nose down
}

TEST(ControlAllocation, DesaturationKeepsRollAndPitchBeforeThrustAndThrustBeforeYaw) {
  const ControlAllocator alloc(AllocatorParams{}, propulsion::PropulsionParams{});
  VehicleState s;
  s.battery_voltage_v = 16.8;
  AllocationRequest r;
  r.force_z_n = -250.0;  // more than the thrust_max leaves with this moment
  r.torque_nm = Eigen::Vector3d(15.0, 0.0, 3.0);
  const AllocationResult a = alloc.allocate(r, s);
  EXPECT_NEAR(a.achieved[0], 15.0, 1e-6);       // roll kept
  EXPECT_NEAR(a.achieved[1], 0.0, 1e-6);        // pitch kept
  EXPECT_GT(a.achieved[4], -250.0);             // the collective gave way
  EXPECT_LT(a.achieved[2], 3.0);                // yaw reduced ...
  EXPECT_GE(a.achieved[2], -1e-9);              // ... never reversed
  EXPECT_TRUE(a.saturation.positive[2]);
  for (double t : a.inputs.throttle) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, 1.0);
  }
}

TEST(ControlAllocation, ThrottleInversionMatchesThePropeller) {
  const propulsion::PropulsionParams pp{};
  const ControlAllocator alloc(AllocatorParams{}, pp);
  const propulsion::Propeller prop(pp.propeller);
  const propulsion::Motor motor(pp.motor, prop.referenceOmega());
  for (double inflow : {0.0, 10.0, 25.0}) {
    const double thr = alloc.throttle_for_thrust(10.0, inflow, 1.225, 15.5);
    const double omega = motor.speedCommand(thr, 15.5);
    EXPECT_NEAR(prop.loads(omega, inflow, 1.225).thrust_n, 10.0, 1e-3) << inflow;
  }
  EXPECT_EQ(alloc.throttle_for_thrust(500.0, 0.0, 1.225, 15.5), 1.0);
  EXPECT_EQ(alloc.throttle_for_thrust(-1.0, 0.0, 1.225, 15.5), 0.0);
}

TEST(ControlMath, ConstrainXyGivesThePositionCorrectionPriority) {
  const Eigen::Vector2d v = constrain_xy({3.0, 0.0}, {0.0, 10.0}, 5.0);
  EXPECT_NEAR(v.norm(), 5.0, 1e-12);
  EXPECT_NEAR(v.x(), 3.0, 1e-12);  // correction kept whole, feed-forward cut to fit
  EXPECT_TRUE(constrain_xy({8.0, 0.0}, {0.0, 1.0}, 5.0).isApprox(Eigen::Vector2d(5.0, 0.0)));
  EXPECT_TRUE(constrain_xy({1.0, 0.0}, {0.0, 1.0}, 5.0).isApprox(Eigen::Vector2d(1.0, 1.0)));
  const Eigen::Vector3d z = limit_tilt(Eigen::Vector3d(1, 0, 1).normalized(), Eigen::Vector3d::UnitZ(), 0.3);
  EXPECT_NEAR(std::acos(z.z()), 0.3, 1e-12);
}

TEST(ControlThrust, AccelerationGivesTiltAndCollective) {
  const ThrustControl tc(ThrustControlParams{});
  const ThrustSetpoint hover = tc.thrust(Eigen::Vector3d::Zero());
  EXPECT_NEAR(hover.collective, ThrustControlParams{}.hover_thrust, 1e-12);
  const ThrustSetpoint fwd = tc.thrust(Eigen::Vector3d(2.0, 0.0, 0.0));
  const Eigen::Quaterniond q = ThrustControl::attitude(fwd.thrust_ned, 0.0);
  const Eigen::Vector3d e = dynamics::euler_from_quaternion(q);
  EXPECT_NEAR(e.y(), -std::atan(2.0 / 9.80665), 1e-9);  // nose down to accelerate north
  const ThrustSetpoint huge = tc.thrust(Eigen::Vector3d(100.0, 0.0, 0.0));
  EXPECT_NEAR(std::acos(-huge.thrust_ned.normalized().z()), ThrustControlParams{}.tilt_max_rad, 1e-9);
  EXPECT_TRUE(tc.thrust(Eigen::Vector3d(0, 0, -50.0)).z_at_max);
  EXPECT_TRUE(tc.thrust(Eigen::Vector3d(0, 0, 50.0)).z_at_min);
}

TEST(ControlAttitude, RateSetpointTurnsTowardTheSetpointAndIsLimited) {
  const AttitudeControl ac(AttitudeControlParams{});
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d r = ac.update(level, dynamics::quaternion_from_euler(0.1, 0.0, 0.0), 0.0);
  EXPECT_GT(r.x(), 0.0);
  EXPECT_NEAR(r.y(), 0.0, 1e-9);
  const Eigen::Vector3d big = ac.update(level, dynamics::quaternion_from_euler(2.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(big.x(), AttitudeControlParams{}.roll_rate_max, 1e-12);
  // Yaw is weighted: a yaw error gives yaw rate yaw_p * error (the weight is compensated in the gain).
  const Eigen::Vector3d y = ac.update(level, dynamics::quaternion_from_euler(0.0, 0.0, 0.05), 0.0);
  EXPECT_NEAR(y.z(), AttitudeControlParams{}.yaw_p * 0.05, 2e-3);
}

TEST(ControlVtol, FrontTransitionTimingTimeoutAndBackTransition) {
  VtolParams p;
  VtolStateMachine m(p);
  EXPECT_TRUE(m.request_fixed_wing(0.0));
  EXPECT_NEAR(m.update(p.f_trans_dur_s / 2, 0.0, 0.0, kNaN).tilt_px4, p.tilt_trans / 2, 1e-12);
  // Fast enough but before the minimum time: still phase 1.
  m.update(1.0, p.arsp_trans_mps + 1, 0.0, kNaN);
  EXPECT_FALSE(m.in_phase2());
  const VtolSchedule blend = m.update(1.5, 0.5 * (p.arsp_blend_mps + p.arsp_trans_mps), 0.0, kNaN);
  EXPECT_NEAR(blend.mc_weight, 0.5, 1e-12);
  m.update(p.trans_min_tm_s + 0.1, p.arsp_trans_mps + 1, 0.0, kNaN);
  EXPECT_TRUE(m.in_phase2());
  m.update(10.0, 20.0, 20.0, p.tilt_fw);
  EXPECT_EQ(m.state(), VtolState::kFixedWing);
  EXPECT_EQ(mavlink_vtol_state(m.state()), 4);
  EXPECT_TRUE(m.request_multirotor(20.0));
  EXPECT_EQ(m.update(20.1, 20.0, 20.0, p.tilt_fw).weight_z, 1.0);
  m.update(21.0, 5.0, 3.0, p.tilt_mc);
  EXPECT_EQ(m.state(), VtolState::kMultirotor);
  // Timeout: never fast enough -> back to multicopter.
  VtolStateMachine slow(p);
  slow.request_fixed_wing(0.0);
  slow.update(p.trans_timeout_s + 0.1, 5.0, 5.0, kNaN);
  EXPECT_EQ(slow.state(), VtolState::kTransitionToMc);
}

TEST(ControlLandDetector, ContactThenLandedThenAirborne) {
  LandDetectorParams p;
  LandDetector d(p);
  d.set_landed(0.0);
  d.update(0.0, 0.0, 0.0, 1.0, false, 1.0);
  EXPECT_FALSE(d.landed());  // climbed past takeoff_height_m
  d.update(1.0, 0.05, 0.0, 0.5, true, 0.1);
  d.update(1.0 + p.ground_contact_time_s, 0.05, 0.0, 0.5, true, 0.1);
  EXPECT_TRUE(d.ground_contact());
  EXPECT_FALSE(d.landed());
  d.update(1.01 + p.ground_contact_time_s + p.landed_time_s, 0.05, 0.0, 0.5, true, 0.1);
  EXPECT_TRUE(d.landed());
  // Hovering thrust never counts as touchdown.
  LandDetector h(p);
  h.set_landed(-10.0);
  h.update(0.0, 0.0, 0.0, 1.0, true, 0.0);
  for (double t = 0.0; t < 5.0; t += 0.1) h.update(t, 0.0, 0.0, 1.0, true, 0.0);
  EXPECT_FALSE(h.landed());
}

}  // namespace
