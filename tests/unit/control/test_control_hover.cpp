// Closed loop with the full KP-2 model (CVODE frames, 250 Hz control): hover hold, recovery from an
// offset, takeoff and landing, a gust.
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"
#include "vdt/control/control_math.hpp"
#include "vdt/dynamics/quaternion.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;
using loop::ClosedLoop;

double tilt_of(const VehicleState& s) {
  const Eigen::Vector3d z = s.attitude * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

TEST(ControlHover, HoldsWithinTenCentimetresForSixtySecondsAfterADisturbedStart) {
  // The hold point is where the controller starts; the attitude starts disturbed (5 deg roll, 3 deg pitch,
  // heading 0.3 rad away from the trim) so that every loop has work to do before the 60 s window.
  Eigen::VectorXd x = loop::hover_state(-20.0);
  const Eigen::Quaterniond q = dynamics::quaternion_from_euler(5.0 * M_PI / 180, 3.0 * M_PI / 180, 0.3);
  x[6] = q.w(); x[7] = q.x(); x[8] = q.y(); x[9] = q.z();
  ClosedLoop cl(x);
  cl.fc.start_airborne();
  const Eigen::Vector3d p0(0.0, 0.0, -20.0);
  double worst_transient = 0.0;
  cl.run(10.0, [&](const VehicleState& s) { worst_transient = std::max(worst_transient, (s.position_ned - p0).norm()); });
  double worst = 0.0;
  double worst_yaw = 0.0;
  cl.run(60.0, [&](const VehicleState& s) {
    worst = std::max(worst, (s.position_ned - p0).norm());
    worst_yaw = std::max(worst_yaw, std::fabs(control::wrap_pi(s.yaw() - 0.3)));
  });
  std::printf("hover: transient %.3f m, then max error %.4f m over 60 s, yaw error %.4f rad\n", worst_transient,
              worst, worst_yaw);
  EXPECT_LT(worst, 0.1);
  EXPECT_LT(worst_yaw, 0.02);
  EXPECT_TRUE(cl.fc.armed());
  EXPECT_FALSE(cl.fc.landed());
}

TEST(ControlHover, TakesOffToTenMetresAndLandsAndDisarms) {
  auto model = loop::kp2_model();
  const auto body = model.resting_on_ground(0.0);
  ClosedLoop cl(model.make_state(body, 0.8, M_PI / 2));
  cl.run(1.0);
  EXPECT_FALSE(cl.fc.armed());
  ASSERT_TRUE(cl.fc.arm());
  cl.run(2.0);  // armed in hold on the ground: nothing leads up, so it stays idle
  EXPECT_TRUE(cl.fc.landed());
  EXPECT_LT(std::fabs(cl.state().position_ned.z() - body.position_ned.z()), 0.01);
  cl.fc.takeoff(10.0);
  double max_up = 0.0;
  double max_climb = 0.0;
  cl.run(15.0, [&](const VehicleState& s) {
    max_up = std::max(max_up, -s.position_ned.z());
    max_climb = std::max(max_climb, -s.velocity_ned.z());
  });
  const VehicleState top = cl.state();
  std::printf("takeoff: altitude %.3f m after 15 s, peak %.3f m, max climb %.2f m/s\n", -top.position_ned.z() + body.position_ned.z(), max_up + body.position_ned.z(),
              max_climb);
  EXPECT_FALSE(cl.fc.landed());
  EXPECT_NEAR(-top.position_ned.z(), 10.0 - body.position_ned.z(), 0.15);
  EXPECT_LT(max_up, 10.5 - body.position_ned.z());
  EXPECT_LT(max_climb, cl.fc.gains().modes.takeoff_speed_mps + 0.3);
  EXPECT_LT(top.position_ned.head<2>().norm(), 0.1);
  EXPECT_EQ(cl.fc.status().mode, FlightMode::kHold) << "a finished take-off holds (PX4 AUTO.TAKEOFF -> LOITER)";
  EXPECT_TRUE(cl.fc.transition_to_fw()) << "and from Hold a transition is allowed";
  EXPECT_TRUE(cl.fc.transition_to_mc()) << "(cancelled before it starts)";

  cl.fc.land();
  double max_descent = 0.0;
  double t_disarm = -1.0;
  cl.run(25.0, [&](const VehicleState& s) {
    max_descent = std::max(max_descent, s.velocity_ned.z());
    if (t_disarm < 0.0 && !cl.fc.armed()) t_disarm = s.time_s;
  });
  const VehicleState end = cl.state();
  std::printf("land: disarmed at t = %.2f s, max descent %.2f m/s, final z %.3f m\n", t_disarm, max_descent,
              end.position_ned.z());
  EXPECT_FALSE(cl.fc.armed());
  EXPECT_TRUE(cl.fc.landed());
  EXPECT_GT(t_disarm, 0.0);
  EXPECT_LT(max_descent, cl.fc.gains().modes.land_speed_mps + 0.2);
  EXPECT_NEAR(end.position_ned.z(), body.position_ned.z(), 0.03);
  EXPECT_LT(end.velocity_ned.norm(), 0.05);
  for (double th : cl.sim.inputs().throttle) EXPECT_EQ(th, 0.0);
}

TEST(ControlHover, RejectsAOneMinusCosineGust) {
  vehicle::SimulatorOptions opt;
  dynamics::WindOptions wind;
  dynamics::DiscreteGust g;
  g.start_time = 5.0;
  g.ramp_time = 1.5;
  g.hold_time = 2.0;
  g.amplitude_ned = Eigen::Vector3d(0.0, 5.0, 0.0);  // 5 m/s from the west, then it dies away
  wind.gusts.push_back(g);
  opt.wind = wind;
  ClosedLoop cl(loop::hover_state(-20.0), opt);
  cl.fc.start_airborne();
  const Eigen::Vector3d p0(0.0, 0.0, -20.0);
  double worst = 0.0;
  double worst_tilt = 0.0;
  cl.run(20.0, [&](const VehicleState& s) {
    worst = std::max(worst, (s.position_ned - p0).norm());
    worst_tilt = std::max(worst_tilt, tilt_of(s));
  });
  double after = 0.0;
  cl.run(10.0, [&](const VehicleState& s) { after = std::max(after, (s.position_ned - p0).norm()); });
  std::printf("gust: peak displacement %.3f m, peak tilt %.2f deg, then max %.3f m\n", worst, worst_tilt * 57.2958,
              after);
  EXPECT_GT(worst, 0.05);  // the gust did push the vehicle
  EXPECT_LT(worst, 1.5);
  EXPECT_LT(worst_tilt, cl.fc.gains().mc.thrust.tilt_max_rad);
  EXPECT_LT(after, 0.1);
}

}  // namespace
