// Closed loop with the full KP-2 model: the seed's square in velocity mode, clamping of commands beyond the
// limits, offboard position step (PX4 type mask), waypoints.
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"
#include "vdt/control/control_math.hpp"
#include "vdt/control/errors.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;
using loop::ClosedLoop;

double tilt_of(const VehicleState& s) {
  const Eigen::Vector3d z = s.attitude * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

// Four 10 s legs at 3 m/s (N, E, S, W) in velocity mode, as the seed's D2P square. Velocity mode has no
// position feedback, so each leg's reference line starts where the vehicle is once the corner is flown
// (the setpoint ramps at MPC_ACC_HOR = 3 m/s^2 for sqrt(2) v / a = 1.4 s, plus ~5 velocity-loop time
// constants 1 / MPC_XY_VEL_P = 0.56 s: 3 s); the cross-track error is the distance from that line for the rest
// of the leg. Bound 0.2 m: what is left is the decay of the velocity integrator charged in the corner
// (~0.05 m/s decaying over a few seconds). The corner overshoot across the new leg is bounded by the ramp
// distance sqrt(2) v^2 / (2 a) = 2.12 m plus 0.3 s of loop lag at 3 m/s (0.9 m): 3 m.
TEST(ControlModes, FliesTheSeedSquareAtThreeMetresPerSecond) {
  ClosedLoop cl(loop::hover_state(-20.0));
  cl.fc.start_airborne();
  cl.run(2.0);
  const Eigen::Vector2d dirs[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  double worst_xt = 0.0, worst_corner = 0.0, worst_speed_err = 0.0, worst_alt = 0.0;
  for (const auto& d : dirs) {
    VelocityCommand c;
    c.velocity_ned << 3.0 * d.x(), 3.0 * d.y(), 0.0;
    cl.fc.set_velocity(c);
    const Eigen::Vector2d corner = cl.state().position_ned.head<2>();
    const Eigen::Vector2d normal(-d.y(), d.x());
    cl.run(3.0, [&](const VehicleState& s) {
      worst_corner = std::max(worst_corner, std::fabs(normal.dot(s.position_ned.head<2>() - corner)));
    });
    const Eigen::Vector2d start = cl.state().position_ned.head<2>();
    cl.run(7.0, [&](const VehicleState& s) {
      worst_xt = std::max(worst_xt, std::fabs(normal.dot(s.position_ned.head<2>() - start)));
      worst_speed_err = std::max(worst_speed_err, std::fabs(d.dot(s.velocity_ned.head<2>()) - 3.0));
      worst_alt = std::max(worst_alt, std::fabs(s.position_ned.z() + 20.0));
    });
  }
  std::printf("square: cross-track %.3f m (after the corner transient), corner overshoot %.3f m, speed error "
              "%.3f m/s, altitude error %.3f m\n",
              worst_xt, worst_corner, worst_speed_err, worst_alt);
  EXPECT_LT(worst_xt, 0.2);
  EXPECT_LT(worst_corner, 3.0);
  EXPECT_LT(worst_speed_err, 0.3);
  EXPECT_LT(worst_alt, 0.3);
}

TEST(ControlModes, ClampsAFiftyMetrePerSecondCommandToTheLimits) {
  ClosedLoop cl(loop::hover_state(-40.0));
  cl.fc.start_airborne();
  cl.run(1.0);
  VelocityCommand c;
  c.velocity_ned << 50.0, 0.0, -20.0;  // far beyond MPC_XY_VEL_MAX and MPC_Z_VEL_MAX_UP
  cl.fc.set_velocity(c);
  const auto& g = cl.fc.gains().mc;
  double max_h = 0.0, max_up = 0.0, max_tilt = 0.0, max_rate = 0.0;
  cl.run(20.0, [&](const VehicleState& s) {
    max_h = std::max(max_h, s.velocity_ned.head<2>().norm());
    max_up = std::max(max_up, -s.velocity_ned.z());
    max_tilt = std::max(max_tilt, tilt_of(s));
    max_rate = std::max(max_rate, s.body_rate.norm());
  });
  const VehicleState end = cl.state();
  std::printf("limits: horizontal %.2f m/s (limit %.1f), climb %.2f m/s (limit %.1f), tilt %.1f deg (limit %.1f), "
              "rate %.2f rad/s; final %.2f m/s\n",
              max_h, g.position.xy_vel_max, max_up, g.position.z_vel_max_up, max_tilt * 57.3,
              g.thrust.tilt_max_rad * 57.3, max_rate, end.velocity_ned.head<2>().norm());
  // Clamped: the overshoot past each limit is the velocity loop's (not the command's 50 m/s or 20 m/s).
  EXPECT_LT(max_h, g.position.xy_vel_max + 0.5);
  EXPECT_GT(end.velocity_ned.x(), g.position.xy_vel_max - 0.5);  // it does fly at the limit
  EXPECT_LT(max_up, g.position.z_vel_max_up + 0.5);
  EXPECT_LT(max_tilt, g.thrust.tilt_max_rad + 0.02);
  EXPECT_LT(max_rate, 2.0);
}

TEST(ControlModes, OffboardFollowsAPositionStepWithThePx4TypeMask) {
  ClosedLoop cl(loop::hover_state(-20.0));
  cl.fc.start_airborne();
  cl.run(1.0);
  const OffboardSetpoint sp = apply_type_mask(type_mask::kPositionOnly, Eigen::Vector3d(5.0, 0.0, -22.0),
                                              Eigen::Vector3d(99, 99, 99), Eigen::Vector3d(99, 99, 99), 0.0, 9.0);
  ASSERT_TRUE(std::isnan(sp.velocity_ned.x()));
  ASSERT_TRUE(std::isnan(sp.yaw_rate_rad_s));
  cl.fc.set_offboard(sp);
  double overshoot = 0.0;
  double t_settle = -1.0;
  const double t0 = cl.sim.time();
  cl.run(15.0, [&](const VehicleState& s) {
    overshoot = std::max(overshoot, s.position_ned.x() - 5.0);
    const double err = (s.position_ned - Eigen::Vector3d(5.0, 0.0, -22.0)).norm();
    if (err > 0.1) t_settle = -1.0;
    else if (t_settle < 0.0) t_settle = s.time_s - t0;
  });
  std::printf("offboard step: overshoot %.3f m, settled within 0.1 m after %.2f s\n", overshoot, t_settle);
  EXPECT_LT(overshoot, 0.5);  // 10 % of the step
  EXPECT_GT(t_settle, 0.0);
  EXPECT_LT(t_settle, 10.0);
  EXPECT_EQ(cl.fc.status().mode, FlightMode::kOffboard);
}

TEST(ControlModes, OffboardVelocityIsFeedForwardWhenAPositionIsGiven) {
  ClosedLoop cl(loop::hover_state(-20.0));
  cl.fc.start_airborne();
  cl.run(1.0);
  // A position moving at 2 m/s north with its velocity as feed-forward: the tracking lag stays small.
  double worst = 0.0;
  for (int k = 0; k < 2500; ++k) {
    const double t = k * cl.dt;
    const OffboardSetpoint sp = apply_type_mask(0b0000'1101'1100'0000, Eigen::Vector3d(2.0 * t, 0.0, -20.0),
                                                Eigen::Vector3d(2.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.0, 0.0);
    cl.fc.set_offboard(sp);
    cl.run(cl.dt);
    if (t > 4.0) worst = std::max(worst, std::fabs(cl.state().position_ned.x() - 2.0 * (t + cl.dt)));
  }
  std::printf("offboard ramp with feed-forward: max lag %.3f m\n", worst);
  EXPECT_LT(worst, 0.15);
}

TEST(ControlModes, WaypointsAreVisitedInOrderAtTheirSpeed) {
  ClosedLoop cl(loop::hover_state(-20.0));
  cl.fc.start_airborne();
  cl.run(1.0);
  WaypointCommand w;
  w.waypoints_ned = {{10.0, 0.0, -20.0}, {10.0, 10.0, -22.0}, {0.0, 10.0, -22.0}};
  w.speed_mps = 3.0;
  cl.fc.follow_waypoints(w);
  double max_speed = 0.0;
  cl.run(30.0, [&](const VehicleState& s) { max_speed = std::max(max_speed, s.velocity_ned.head<2>().norm()); });
  std::printf("waypoints: index %zu, final error %.3f m, max speed %.2f m/s\n", cl.fc.status().waypoint_index,
              (cl.state().position_ned - w.waypoints_ned.back()).norm(), max_speed);
  EXPECT_EQ(cl.fc.status().waypoint_index, 2u);
  EXPECT_LT((cl.state().position_ned - w.waypoints_ned.back()).norm(), 0.1);
  EXPECT_LT(max_speed, 3.3);
}

TEST(ControlModes, RejectsBadCommands) {
  ClosedLoop cl(loop::hover_state(-20.0));
  EXPECT_THROW(cl.fc.takeoff(-1.0), CommandError);
  EXPECT_THROW(cl.fc.follow_waypoints(WaypointCommand{}), CommandError);
  EXPECT_THROW(cl.fc.set_offboard(OffboardSetpoint{}), CommandError);
  VelocityCommand v;
  v.velocity_ned.x() = std::nan("");
  EXPECT_THROW(cl.fc.set_velocity(v), CommandError);
  EXPECT_THROW(cl.fc.update(cl.state(), 0.0), CommandError);
  EXPECT_THROW(apply_type_mask(0x0FFF & ~type_mask::kIgnoreYaw, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Zero(), 0.0, 0.0),
               CommandError);
  EXPECT_THROW(apply_type_mask(type_mask::kForceSet | 0b111'111, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                               Eigen::Vector3d::Zero(), 0.0, 0.0),
               CommandError);
}

}  // namespace
