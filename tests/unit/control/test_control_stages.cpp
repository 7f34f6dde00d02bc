// The cascade stages one by one: allocation against the propulsion model, desaturation priorities, the
// geometric helpers, the attitude law's signs, the VTOL schedule and the land detector.
#include <gtest/gtest.h>

#include <numbers>

#include "vdt/control/allocator.hpp"
#include "vdt/control/attitude_control.hpp"
#include "vdt/control/back_transition_brake.hpp"
#include "vdt/control/control_math.hpp"
#include "vdt/control/errors.hpp"
#include "vdt/control/fw_navigator.hpp"
#include "vdt/control/l1_guidance.hpp"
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

// The differential-tilt column is the front thrust's lever: left delta_t - d/2, right + d/2 turns the left
// thrust forward and the right one back, a yaw moment of T d (|y_left| + |y_right|) / 2 at hover, nose right.
TEST(ControlAllocation, DifferentialTiltColumnIsTheFrontThrustLever) {
  const propulsion::PropulsionParams pp{};
  const ControlAllocator alloc(AllocatorParams{}, pp);
  const double d = 0.05, t = 29.0;
  const Effectiveness b = alloc.effectiveness({kPi / 2, kPi / 2}, 0.0, {t, t}, d);
  const double arm = 0.5 * (std::fabs(pp.rotors[propulsion::kFrontLeft].position_m.y()) +
                            std::fabs(pp.rotors[propulsion::kFrontRight].position_m.y()));
  EXPECT_NEAR(b(2, kDifferentialTilt), t * d * arm, 1e-9);
  EXPECT_GT(b(2, kDifferentialTilt), 0.0);
  EXPECT_NEAR(b(1, kDifferentialTilt), 0.0, 1e-9);  // the two pitch levers cancel
  EXPECT_NEAR(b(3, kDifferentialTilt), 0.0, 1e-9);  // and so do the forward forces
  // No thrust or no step: no column.
  EXPECT_EQ(alloc.effectiveness({kPi / 2, kPi / 2}, 0.0, {0.0, 0.0}, d).col(kDifferentialTilt).norm(), 0.0);
  EXPECT_EQ(alloc.effectiveness({kPi / 2, kPi / 2}, 0.0, {t, t}, 0.0).col(kDifferentialTilt).norm(), 0.0);
  // Against the exact geometry: the yaw of the two tilted rotors equals the column to first order.
  const auto& fl = pp.rotors[propulsion::kFrontLeft];
  const auto& fr = pp.rotors[propulsion::kFrontRight];
  const auto moment = [&](double left, double right) {
    return (t * (fl.position_m.cross(fl.axis(left)) + fr.position_m.cross(fr.axis(right)))).z();
  };
  const double exact = moment(kPi / 2 - d / 2, kPi / 2 + d / 2) - moment(kPi / 2, kPi / 2);
  EXPECT_NEAR(b(2, kDifferentialTilt), exact, 1e-3 * std::fabs(exact));
}

TEST(ControlAllocation, SplitTiltKeepsTheDifferenceInsideTheStops) {
  const auto hover = ControlAllocator::split_tilt(kPi / 2, 0.1);  // at the upper stop only the left one moves
  EXPECT_NEAR(hover[0], kPi / 2 - 0.1, 1e-12);
  EXPECT_NEAR(hover[1], kPi / 2, 1e-12);
  const auto back = ControlAllocator::split_tilt(kPi / 2, -0.1);
  EXPECT_NEAR(back[0], kPi / 2, 1e-12);
  EXPECT_NEAR(back[1], kPi / 2 - 0.1, 1e-12);
  const auto mid = ControlAllocator::split_tilt(0.8, 0.1);  // away from the stops: symmetric
  EXPECT_NEAR(mid[0], 0.75, 1e-12);
  EXPECT_NEAR(mid[1], 0.85, 1e-12);
  const auto cruise = ControlAllocator::split_tilt(0.0, 0.1);
  EXPECT_NEAR(cruise[0], 0.0, 1e-12);
  EXPECT_NEAR(cruise[1], 0.1, 1e-12);
}

// Hover on a sagging battery (14.8 V: full throttle is 78 % of the static thrust), 2.3 N m of yaw asked for:
// the reaction torque of the rotors alone runs into the upper thrust bound near 2 N m. The tilt steps out (at
// most what a servo travels in one time constant per cycle); once the servos stand apart the moment asked for
// is met, and the propulsion model agrees with the allocator's count. (At 16.8 V the lower bound limits
// first: the rotor that would have to tilt forward is the one the reaction-torque yaw unloads, and the 90 deg
// stop keeps the loaded one from tilting back; docs/CONTROL.md.)
TEST(ControlAllocation, DifferentialTiltMakesUpTheYawTheRotorsCannotGive) {
  const propulsion::PropulsionParams pp{};
  const ControlAllocator alloc(AllocatorParams{}, pp);
  const propulsion::PropulsionSystem ps(pp);
  AllocationRequest r;
  r.torque_nm = Eigen::Vector3d(0.0, 0.0, 2.3);
  r.force_z_n = -116.0;
  r.front_thrust_n = {29.0, 29.0};
  VehicleState s;
  s.battery_voltage_v = 14.8;
  s.tilt_rad = {kPi / 2, kPi / 2};
  AllocationRequest off = r;
  off.differential_tilt_share = 0.0;
  const AllocationResult rotors_only = alloc.allocate(off, s);
  EXPECT_LT(rotors_only.achieved[2], 2.1);
  EXPECT_TRUE(rotors_only.saturation.positive[2]);
  EXPECT_EQ(rotors_only.inputs.tilt_rad[0], rotors_only.inputs.tilt_rad[1]);  // off: no differential
  // Servos level: the allocator asks for at most one step, left forward (nose right), within the stops.
  const AllocationResult first = alloc.allocate(r, s);
  const double step = pp.tilt_actuators[0].rate_limit_rad_s * pp.tilt_actuators[0].time_constant_s;
  EXPECT_GT(first.inputs.tilt_rad[1] - first.inputs.tilt_rad[0], 0.5 * step);
  EXPECT_LE(first.inputs.tilt_rad[1] - first.inputs.tilt_rad[0], step + 1e-12);
  EXPECT_LE(first.inputs.tilt_rad[1], kPi / 2 + 1e-12);
  // Servos already 9 deg apart: the yaw is met, and by the propulsion model too.
  s.tilt_rad = {kPi / 2 - 9.0 / 57.2958, kPi / 2};
  const AllocationResult out = alloc.allocate(r, s);
  EXPECT_NEAR(out.achieved[2], 2.3, 1e-3);
  EXPECT_FALSE(out.saturation.positive[2]);
  EXPECT_NEAR(out.achieved[0], 0.0, 1e-3);
  EXPECT_NEAR(out.achieved[1], 0.0, 1e-3);
  EXPECT_NEAR(out.achieved[4], -116.0, 0.1);
  auto x = ps.initialState(0.8, kPi / 2);
  x[static_cast<std::size_t>(propulsion::PropulsionSystem::tiltIndex(propulsion::kTiltLeft))] = s.tilt_rad[0];
  x[static_cast<std::size_t>(propulsion::PropulsionSystem::tiltIndex(propulsion::kTiltRight))] =
      s.tilt_rad[1];
  for (int i = 0; i < 4; ++i) {
    x[static_cast<std::size_t>(propulsion::PropulsionSystem::omegaIndex(i))] =
        ps.motor().speedCommand(out.inputs.throttle[static_cast<std::size_t>(i)], 14.8);
  }
  propulsion::PropulsionInputs pin;
  pin.throttle = out.inputs.throttle;
  pin.tilt_command_rad = s.tilt_rad;  // the servos where they are (the step's command still ahead of them)
  std::array<double, propulsion::PropulsionSystem::kStates> xdot{};
  propulsion::PropulsionOutputs po;
  ps.derivatives(x, pin, xdot, po);
  double yaw = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& g = pp.rotors[i];
    const auto& ro = po.rotors[i];
    yaw += (g.position_m.cross(ro.force_body) - propulsion::spinSign(g.spin) * ro.torque_nm * ro.axis).z();
  }
  // The model sees the servos where they are; the allocator counted its next step too (<= one step's yaw).
  const double step_yaw =
      std::fabs(alloc.effectiveness(s.tilt_rad, 0.0, r.front_thrust_n, step)(2, kDifferentialTilt));
  EXPECT_NEAR(yaw, 2.3, step_yaw + 0.05);
}

TEST(ControlAllocation, DifferentialTiltIsOffInFixedWingAndHonoursItsLimit) {
  const propulsion::PropulsionParams pp{};
  const AllocatorParams ap{};
  const ControlAllocator alloc(ap, pp);
  VehicleState s;
  s.battery_voltage_v = 16.8;
  AllocationRequest r;
  r.torque_nm = Eigen::Vector3d(0.0, 0.0, 8.0);  // far beyond anything: the tilt runs to its limit
  r.force_z_n = -116.0;
  r.front_thrust_n = {29.0, 29.0};
  s.tilt_rad = {kPi / 2 - ap.differential_tilt_max_rad + 0.01, kPi / 2};
  const AllocationResult a = alloc.allocate(r, s);
  EXPECT_NEAR(a.inputs.tilt_rad[1] - a.inputs.tilt_rad[0], ap.differential_tilt_max_rad, 1e-9);
  for (double t : a.inputs.tilt_rad) {
    EXPECT_GE(t, 0.0);
    EXPECT_LE(t, kPi / 2);
  }
  // Fixed wing (share 0): the tilt command is the collective, whatever the servos still show.
  AllocationRequest fw;
  fw.weight_x = 1.0;
  fw.weight_z = 0.0;
  fw.force_x_n = 10.0;
  fw.torque_nm = Eigen::Vector3d(0.0, 0.0, 1.0);
  fw.tilt_command_rad = {0.0, 0.0};
  fw.rear_rotor_limit = 0.0;
  fw.differential_tilt_share = 0.0;
  s.tilt_rad = {0.02, 0.0};
  s.air_velocity_body = Eigen::Vector3d(25.0, 0.0, 0.0);
  const AllocationResult f = alloc.allocate(fw, s);
  EXPECT_EQ(f.inputs.tilt_rad[0], 0.0);
  EXPECT_EQ(f.inputs.tilt_rad[1], 0.0);
  EXPECT_EQ(f.actuators[kDifferentialTilt], 0.0);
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
  // Differential tilt for yaw: full in multicopter, none in fixed wing.
  VtolStateMachine share(p);
  EXPECT_EQ(share.update(0.0, 0.0, 0.0, p.tilt_mc).differential_tilt_share, 1.0);
  EXPECT_EQ(m.update(21.5, 5.0, 3.0, p.tilt_mc).differential_tilt_share, 1.0);
  EXPECT_EQ(m.back_transition_end(), BackTransitionEnd::kSpeedReached);
  // Timeout: never fast enough -> back to multicopter.
  VtolStateMachine slow(p);
  slow.request_fixed_wing(0.0);
  slow.update(p.trans_timeout_s + 0.1, 5.0, 5.0, kNaN);
  EXPECT_EQ(slow.state(), VtolState::kTransitionToMc);
  // A back transition that stays fast ends on VT_B_TRANS_DUR once the tilt is back, and says so.
  const double t0 = p.trans_timeout_s + 0.1;
  slow.update(t0 + p.b_trans_dur_s + 0.1, 15.0, 15.0, p.tilt_mc);
  EXPECT_EQ(slow.state(), VtolState::kMultirotor);
  EXPECT_EQ(slow.back_transition_end(), BackTransitionEnd::kTimeout);
  EXPECT_EQ(name(slow.back_transition_end()), "timeout");
}

TEST(ControlVtol, FixedWingHasNoDifferentialTilt) {
  VtolParams p;
  VtolStateMachine m(p);
  m.request_fixed_wing(0.0);
  m.update(1.0, p.arsp_trans_mps + 1, 0.0, kNaN);
  m.update(p.trans_min_tm_s + 0.1, p.arsp_trans_mps + 1, 0.0, kNaN);
  m.update(10.0, 20.0, 20.0, p.tilt_fw);
  ASSERT_EQ(m.state(), VtolState::kFixedWing);
  EXPECT_EQ(m.update(10.1, 20.0, 20.0, p.tilt_fw).differential_tilt_share, 0.0);
}

// PX4 back-transition braking: pitch up while braking too gently, never down, never past the limit.
TEST(ControlVtol, BackTransitionBrakePitchesUpToTrackTheDeceleration) {
  VtolParams p;
  BackTransitionBrake brake(p);
  const Eigen::Vector2d v(20.0, 0.0);
  double pitch = 0.0;
  for (int k = 0; k < 250; ++k) pitch = brake.update(v, Eigen::Vector2d(-0.5, 0.0), 0.004);  // too gentle
  EXPECT_NEAR(pitch, p.b_dec_i * (1.2 * p.b_dec_mss - 0.5) * 1.0, 1e-9);
  for (int k = 0; k < 100000; ++k) pitch = brake.update(v, Eigen::Vector2d(0.0, 0.0), 0.004);
  EXPECT_NEAR(pitch, p.b_pitch_max_rad, 1e-12);
  for (int k = 0; k < 100000; ++k) pitch = brake.update(v, Eigen::Vector2d(-5.0, 0.0), 0.004);  // too hard
  EXPECT_EQ(pitch, 0.0);
}

// PX4 navigate_loiter: on the circle, flying round it the configured way, the command is the centripetal
// acceleration V^2 / R toward the centre; outside, flying away, it turns back toward the centre.
TEST(ControlL1, LoiterAsksForTheCircleAndCapturesFromOutside) {
  const L1Guidance l1(L1Params{});
  const Eigen::Vector2d c(100.0, -50.0);
  const double r = 150.0, v = 25.0;
  // North of the centre flying east: clockwise (a right turn, positive lateral acceleration).
  const L1Output cw = l1.loiter(c, r, LoiterDirection::kClockwise, c + Eigen::Vector2d(r, 0.0), {0.0, v});
  EXPECT_TRUE(cw.circle_mode);
  EXPECT_NEAR(cw.lateral_acc_mps2, v * v / r, 1e-9);
  EXPECT_NEAR(cw.cross_track_m, 0.0, 1e-9);
  // Same place flying west: counter-clockwise, a left turn.
  const L1Output ccw =
      l1.loiter(c, r, LoiterDirection::kCounterClockwise, c + Eigen::Vector2d(r, 0.0), {0.0, -v});
  EXPECT_NEAR(ccw.lateral_acc_mps2, -v * v / r, 1e-9);
  // 100 m outside, flying away from the centre: capture, turning back (either way is a turn toward it).
  const L1Output out =
      l1.loiter(c, r, LoiterDirection::kClockwise, c + Eigen::Vector2d(r + 100.0, 0.0), {v, 0.0});
  EXPECT_NEAR(out.cross_track_m, 100.0, 1e-9);
  EXPECT_NEAR(std::fabs(out.roll_rad), L1Params{}.roll_max_rad, 1e-9);
  // L1 distance: damping * period * V / pi.
  EXPECT_NEAR(l1.l1_distance(v), 0.75 * 15.0 * v / kPi, 1e-12);
}

namespace nav {
VehicleState at(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  VehicleState s;
  s.position_ned = p;
  s.velocity_ned = v;
  return s;
}
}  // namespace nav

TEST(ControlFwNavigator, VelocityModeCourseAirspeedAndAltitudeRamp) {
  const TecsParams tecs{};
  FwNavigator n(FwNavigationParams{}, tecs, L1Params{});
  VehicleState s = nav::at({0.0, 0.0, -100.0}, {25.0, 0.0, 0.0});
  n.enter(s, 0.0);
  // East at 40 m/s: course 90 deg, airspeed clamped to the maximum, the line locked through the aircraft.
  FwSetpoint sp = n.velocity({0.0, 40.0, 0.0}, 0.0, s, 0.004);
  EXPECT_NEAR(sp.course_rad, kPi / 2, 1e-12);
  EXPECT_EQ(sp.airspeed_mps, tecs.airspeed_max_mps);
  EXPECT_TRUE(sp.point.isApprox(s.position_ned.head<2>()));
  // Below the deadband: the course stays, trim airspeed.
  sp = n.velocity({0.3, 0.2, 0.0}, 0.0, s, 0.004);
  EXPECT_NEAR(sp.course_rad, kPi / 2, 1e-12);
  EXPECT_EQ(sp.airspeed_mps, tecs.airspeed_trim_mps);
  // 5 m/s up asked, the climb limit (3 m/s) given: the altitude setpoint ramps at it, feed-forward included.
  for (int k = 0; k < 250; ++k) sp = n.velocity({0.0, 20.0, -5.0}, 0.0, s, 0.004);
  EXPECT_NEAR(sp.climb_rate_mps, tecs.climb_max_mps, 1e-12);
  EXPECT_NEAR(sp.altitude_m, 100.0 + tecs.climb_max_mps * 1.0, 1e-9);
  // ... but never more than climb_max / altitude_gain ahead of an aircraft that does not follow.
  for (int k = 0; k < 10000; ++k) sp = n.velocity({0.0, 20.0, -5.0}, 0.0, s, 0.004);
  EXPECT_NEAR(sp.altitude_m, 100.0 + tecs.climb_max_mps / tecs.altitude_gain, 1e-9);
  // A yaw rate turns the course; repeating the same velocity command does not undo it.
  const double before = sp.course_rad;
  for (int k = 0; k < 250; ++k) sp = n.velocity({0.0, 20.0, 0.0}, 0.1, s, 0.004);
  EXPECT_NEAR(sp.course_rad - before, 0.1, 1e-9);
}

TEST(ControlFwNavigator, PositionAndWaypointsFlyLinesThenLoiter) {
  FwNavigator n(FwNavigationParams{}, TecsParams{}, L1Params{});
  const Eigen::Vector3d v(25.0, 0.0, 0.0);
  n.enter(nav::at({0.0, 0.0, -100.0}, v), 0.0);
  const Eigen::Vector3d target(0.0, 1000.0, -120.0);
  FwSetpoint sp = n.fly_to(target, kNaN, nav::at({0.0, 0.0, -100.0}, v));
  EXPECT_EQ(sp.kind, FwPathKind::kLine);
  EXPECT_NEAR(sp.course_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(sp.altitude_m, 120.0, 1e-12);
  EXPECT_EQ(sp.airspeed_mps, TecsParams{}.airspeed_trim_mps);
  // Within the L1 distance of the target: the loiter around it, and it stays a loiter.
  const double accept = n.acceptance_radius(25.0);
  sp = n.fly_to(target, kNaN, nav::at(target + Eigen::Vector3d(0.0, -0.9 * accept, 0.0), v));
  EXPECT_EQ(sp.kind, FwPathKind::kLoiter);
  EXPECT_TRUE(sp.point.isApprox(target.head<2>()));
  EXPECT_EQ(sp.radius_m, FwNavigationParams{}.loiter_radius_m);
  sp = n.fly_to(target, kNaN, nav::at(target + Eigen::Vector3d(0.0, -3.0 * accept, 0.0), v));
  EXPECT_EQ(sp.kind, FwPathKind::kLoiter);
  EXPECT_THROW(n.fly_to(Eigen::Vector3d(kNaN, 0.0, 0.0), kNaN, nav::at({0.0, 0.0, -100.0}, v)), CommandError);

  const std::vector<Eigen::Vector3d> w = {{500.0, 0.0, -100.0}, {500.0, 500.0, -110.0}};
  n.enter(nav::at({0.0, 0.0, -100.0}, v), 0.0);
  std::size_t i = 0;
  sp = n.waypoints(w, i, kNaN, nav::at({0.0, 0.0, -100.0}, v));
  EXPECT_EQ(i, 0u);
  EXPECT_NEAR(sp.course_rad, 0.0, 1e-12);
  sp = n.waypoints(w, i, kNaN, nav::at({500.0 - 0.9 * accept, 0.0, -100.0}, v));  // switches to the next leg
  EXPECT_EQ(i, 1u);
  EXPECT_EQ(sp.kind, FwPathKind::kLine);
  EXPECT_NEAR(sp.course_rad, kPi / 2, 1e-12);  // from the waypoint just reached to the next
  EXPECT_TRUE(sp.point.isApprox(w[0].head<2>()));
  sp = n.waypoints(w, i, kNaN, nav::at({500.0, 500.0 - 0.5 * accept, -110.0}, v));
  EXPECT_EQ(i, 1u);  // the last one: no further index
  EXPECT_EQ(sp.kind, FwPathKind::kLoiter);
  EXPECT_NEAR(sp.altitude_m, 110.0, 1e-12);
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
