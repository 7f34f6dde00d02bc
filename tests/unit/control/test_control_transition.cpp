// Closed loop with the full KP-2 model: front transition to 25 m/s airplane-mode cruise and back, with the
// altitude held.
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"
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
    if (cl.fc.status().vtol_state == VtolState::kFixedWing) max_xt = std::max(max_xt, std::fabs(s.position_ned.y()));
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
  std::printf("back transition: MC after %.2f s; altitude min %.2f (start %.2f) m; now speed %.2f m/s\n", t_mc,
              min_h2, h1, s.velocity_ned.norm());
  EXPECT_GT(t_mc, 0.0);
  EXPECT_EQ(cl.fc.status().vtol_state, VtolState::kMultirotor);
  EXPECT_GT(min_h2, h1 - 2.0);
  EXPECT_LT(s.velocity_ned.norm(), 0.3);
  EXPECT_GT(s.tilt_rad[0], 1.55);
}

}  // namespace
