// Closed loop with the full KP-2 model: front transition to 25 m/s airplane-mode cruise and back, with the
// altitude held.
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"
#include "fw_flight.hpp"
#include "vdt/dynamics/quaternion.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;
using loop::ClosedLoop;

TEST(ControlTransition, FrontTransitionToCruiseAndBackLosesLessThanTwoMetres) {
  ClosedLoop cl(loop::hover_state(-50.0));
  cl.fc.start_airborne();
  cl.run(2.0);
  const double h0 = 50.0;
  ASSERT_TRUE(cl.fc.transition_to_fw());
  double min_h = 1e9, max_h = -1e9, t_fw = -1.0, max_xt = 0.0;
  const double t0 = cl.sim.time();
  cl.run(40.0, [&](const VehicleState& s) {
    min_h = std::min(min_h, -s.position_ned.z());
    max_h = std::max(max_h, -s.position_ned.z());
    if (t_fw < 0.0 && cl.fc.status().vtol_state == VtolState::kFixedWing) t_fw = s.time_s - t0;
    // Off the line through the transition (once in fixed wing the Hold mode loiters).
    if (t_fw < 0.0) max_xt = std::max(max_xt, std::fabs(s.position_ned.y()));
  });
  VehicleState s = cl.state();
  const Eigen::Vector3d e = dynamics::euler_from_quaternion(s.attitude);
  std::printf("front transition: FW after %.2f s; altitude min %.2f max %.2f m; now airspeed %.2f m/s, pitch %.2f "
              "deg, tilt %.1f deg, rear throttle %.3f, cross-track %.2f m\n",
              t_fw, min_h, max_h, s.airspeed(), e.y() * 57.3, s.tilt_rad[0] * 57.3, cl.sim.inputs().throttle[1],
              max_xt);
  EXPECT_GT(t_fw, 0.0);
  EXPECT_EQ(cl.fc.status().vtol_state, VtolState::kFixedWing);
  EXPECT_GT(min_h, h0 - 2.0);
  EXPECT_NEAR(s.airspeed(), 25.0, 1.0);
  EXPECT_LT(s.tilt_rad[0], 0.02);
  EXPECT_EQ(cl.sim.inputs().throttle[1], 0.0);  // rear rotors stopped in airplane mode

  ASSERT_TRUE(cl.fc.transition_to_mc());
  double min_h2 = 1e9, t_mc = -1.0;
  const double t1 = cl.sim.time();
  const double h1 = -s.position_ned.z();
  cl.run(30.0, [&](const VehicleState& st) {
    min_h2 = std::min(min_h2, -st.position_ned.z());
    if (t_mc < 0.0 && cl.fc.status().vtol_state == VtolState::kMultirotor) t_mc = st.time_s - t1;
  });
  s = cl.state();
  std::printf("back transition: MC after %.2f s (%s); altitude min %.2f (start %.2f) m; now speed %.2f m/s\n",
              t_mc, std::string(name(cl.fc.status().back_transition_end)).c_str(), min_h2, h1,
              s.velocity_ned.norm());
  EXPECT_GT(t_mc, 0.0);
  EXPECT_EQ(cl.fc.status().vtol_state, VtolState::kMultirotor);
  EXPECT_GT(min_h2, h1 - 2.0);
  EXPECT_LT(s.velocity_ned.norm(), 0.3);
  EXPECT_GT(s.tilt_rad[0], 1.55);
}

// PX4 tiltrotor: the back transition ends once the tilt is back and the forward speed is below the exit speed
// (MPC_XY_CRUISE), braking by pitch at VT_B_DEC_MSS; VT_B_TRANS_DUR is the fallback. From 25 m/s to 6 m/s at
// 2 m/s^2 takes 9.5 s, so a braking that is not tracked ends on the 10 s timeout.
TEST(ControlTransition, BackTransitionEndsOnTheSpeedCriterionBeforeTheTimeout) {
  ClosedLoop cl(loop::hover_state(-50.0));
  loop::start_transition(cl);
  VelocityCommand north;
  north.velocity_ned << 25.0, 0.0, 0.0;
  cl.fc.set_velocity(north);
  loop::wait_fixed_wing(cl);
  cl.run(15.0);
  const auto& v = cl.fc.gains().vtol;
  VehicleState s = cl.state();
  const double h0 = -s.position_ned.z();
  const double v0 = s.velocity_ned.head<2>().norm();
  ASSERT_NEAR(v0, 25.0, 1.0);
  ASSERT_TRUE(cl.fc.transition_to_mc());
  const double t0 = cl.sim.time();
  double min_h = 1e9, max_h = -1e9, t_mc = -1.0, v_mc = 0.0, t_18 = -1.0, t_10 = -1.0;
  cl.run(v.b_trans_dur_s + 5.0, [&](const VehicleState& st) {
    const double gs = st.velocity_ned.head<2>().norm();
    min_h = std::min(min_h, -st.position_ned.z());
    max_h = std::max(max_h, -st.position_ned.z());
    if (t_18 < 0.0 && gs < 18.0) t_18 = st.time_s - t0;
    if (t_10 < 0.0 && gs < 10.0) t_10 = st.time_s - t0;
    if (t_mc < 0.0 && cl.fc.status().vtol_state == VtolState::kMultirotor) {
      t_mc = st.time_s - t0;
      v_mc = gs;
    }
  });
  const auto& status = cl.fc.status();
  const double decel = (18.0 - 10.0) / (t_10 - t_18);
  std::printf(
      "back transition: %s after %.2f s (timeout %.1f s) at %.2f m/s; deceleration 18 -> 10 m/s %.2f m/s^2 "
      "(VT_B_DEC_MSS %.1f); altitude %.2f .. %.2f m from %.2f m\n",
      std::string(name(status.back_transition_end)).c_str(), status.back_transition_s, v.b_trans_dur_s, v_mc,
      decel, v.b_dec_mss, min_h, max_h, h0);
  EXPECT_EQ(status.vtol_state, VtolState::kMultirotor);
  EXPECT_EQ(status.back_transition_end, BackTransitionEnd::kSpeedReached);
  EXPECT_LT(status.back_transition_s, v.b_trans_dur_s);
  EXPECT_NEAR(status.back_transition_s, t_mc, 0.01);
  EXPECT_LT(v_mc, v.b_exit_speed_mps);
  EXPECT_GT(decel, 0.9 * v.b_dec_mss);        // tracked (the integrator aims at 1.2 x VT_B_DEC_MSS)
  EXPECT_LT(decel, 1.2 * v.b_dec_mss + 0.5);  // and not a stall-braking lurch
  EXPECT_GT(min_h, h0 - 2.0);
  // The wing carries the whole weight at 25 m/s at alpha ~ 0: a pitch-up brake zooms. Energy bound: the
  // kinetic energy between 25 and 6 m/s is a 30 m climb, minus the drag's work (>= the 10.6 N cruise drag
  // over the ~100 m braking distance, 9 m): 21 m.
  EXPECT_LT(max_h - h0, 21.0);
  cl.run(15.0);
  s = cl.state();
  EXPECT_EQ(status.mode, FlightMode::kHold);
  EXPECT_LT(s.velocity_ned.norm(), 0.3);  // stopped and holding where it stopped
}

TEST(ControlTransition, LandInFixedWingTransitionsBackThenLandsAndDisarms) {
  ClosedLoop cl(loop::hover_state(-30.0));
  loop::start_transition(cl);
  loop::wait_fixed_wing(cl);
  cl.run(5.0);
  cl.fc.land();
  EXPECT_EQ(cl.fc.status().mode, FlightMode::kLand);
  cl.run(0.1);
  EXPECT_EQ(cl.fc.status().vtol_state, VtolState::kTransitionToMc);  // PX4 VTOL land: back transition first
  bool was_mc = false, mc_before_landed = false;
  double t = 0.0;
  while (cl.fc.armed() && t < 150.0) {
    cl.run(0.5);
    t += 0.5;
    if (cl.fc.status().vtol_state == VtolState::kMultirotor) was_mc = true;
    if (was_mc && cl.fc.status().mode == FlightMode::kLand) mc_before_landed = true;
  }
  const VehicleState s = cl.state();
  std::printf("land in FW: disarmed after %.1f s at %.2f m, speed %.3f m/s\n", t, -s.position_ned.z(),
              s.velocity_ned.norm());
  EXPECT_TRUE(mc_before_landed);
  EXPECT_FALSE(cl.fc.armed());
  EXPECT_TRUE(cl.fc.landed());
  EXPECT_LT(-s.position_ned.z(), 0.5);
  EXPECT_LT(s.velocity_ned.norm(), 0.05);
  for (double thr : cl.sim.inputs().throttle) EXPECT_EQ(thr, 0.0);
}

TEST(ControlTransition, FrontTransitionIsDeniedInLandAndTakeoff) {
  ClosedLoop cl(loop::hover_state(-30.0));
  cl.fc.start_airborne();
  cl.run(0.5);
  cl.fc.land();
  EXPECT_FALSE(cl.fc.transition_to_fw());  // PX4: DO_VTOL_TRANSITION MC -> FW denied in Land and Takeoff
  cl.fc.takeoff(40.0);
  EXPECT_FALSE(cl.fc.transition_to_fw());
  cl.fc.hold();
  EXPECT_TRUE(cl.fc.transition_to_fw());
}

}  // namespace
