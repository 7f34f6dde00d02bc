// Closed loop with the full KP-2 model in airplane mode: every operator mode flown the PX4 fixed-wing way
// (velocity -> course / airspeed / climb rate, hold -> loiter, waypoints -> L1 legs and a loiter at the end,
// position -> line then loiter, takeoff refused).
#include <gtest/gtest.h>

#include <cstdio>

#include "closed_loop.hpp"
#include "fw_flight.hpp"
#include "vdt/control/errors.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;
using loop::ClosedLoop;
constexpr double kPi = std::numbers::pi;

// The L1 distance at a ground speed (PX4: damping * period * V / pi), the waypoint acceptance radius in FW.
double l1_distance(const ControlGains& g, double v) {
  return g.fw.l1.damping * g.fw.l1.period_s * v / kPi;
}

TEST(ControlFwModes, VelocityGivesCourseAirspeedClimbRateAndYawRateTurns) {
  ClosedLoop cl(loop::hover_state(-60.0));
  loop::start_transition(cl);
  VelocityCommand north;
  north.velocity_ned << 25.0, 0.0, 0.0;
  cl.fc.set_velocity(north);
  loop::wait_fixed_wing(cl);
  cl.run(10.0);
  ASSERT_EQ(cl.fc.status().mode, FlightMode::kVelocity);

  // 90 deg course change: velocity east.
  VelocityCommand east;
  east.velocity_ned << 0.0, 25.0, 0.0;
  cl.fc.set_velocity(east);
  const double h0 = -cl.state().position_ned.z();
  double max_alt_err = 0.0, overshoot = 0.0, t_settled = -1.0;
  const double t0 = cl.sim.time();
  cl.run(30.0, [&](const VehicleState& s) {
    max_alt_err = std::max(max_alt_err, std::fabs(-s.position_ned.z() - h0));
    const double err = loop::wrap(loop::course_of(s) - kPi / 2);
    overshoot = std::max(overshoot, err);
    if (std::fabs(err) > 3.0 / 57.3)
      t_settled = -1.0;
    else if (t_settled < 0.0)
      t_settled = s.time_s - t0;
  });
  VehicleState s = cl.state();
  const double course_err = loop::wrap(loop::course_of(s) - kPi / 2);
  std::printf(
      "FW velocity: course within 3 deg after %.1f s (overshoot %.1f deg, final %.2f deg), altitude within "
      "%.2f m, airspeed %.2f m/s, cross-track %.2f m\n",
      t_settled, overshoot * 57.3, course_err * 57.3, max_alt_err, s.airspeed(),
      cl.fc.status().cross_track_m);
  // A 90 deg turn at the 30 deg roll limit takes (pi/2) V / (g tan 30) = 6.9 s; 15 s allows for the roll-in
  // and the L1 capture of the locked line.
  EXPECT_GT(t_settled, 0.0);
  EXPECT_LT(t_settled, 15.0);
  EXPECT_LT(overshoot, 10.0 / 57.3);
  EXPECT_LT(std::fabs(course_err), 1.0 / 57.3);
  EXPECT_LT(max_alt_err, 2.0);
  EXPECT_NEAR(s.airspeed(), 25.0, 1.0);
  EXPECT_LT(std::fabs(cl.fc.status().cross_track_m), 1.0);

  // Airspeed from |v_h| (22 m/s, inside [min, max]) and 2 m/s of climb: the altitude setpoint ramps at that
  // rate.
  VelocityCommand climb;
  climb.velocity_ned << 0.0, 22.0, -2.0;
  cl.fc.set_velocity(climb);
  cl.run(5.0);
  const double h1 = -cl.state().position_ned.z();
  cl.run(15.0);
  s = cl.state();
  const double rate = (-s.position_ned.z() - h1) / 15.0;
  std::printf("FW climb: %.2f m/s for 2.0 commanded, airspeed %.2f m/s for 22\n", rate, s.airspeed());
  EXPECT_NEAR(rate, 2.0, 0.2);
  EXPECT_NEAR(s.airspeed(), 22.0, 1.0);

  // A yaw rate turns the course at that rate (below what the roll limit allows at 22 m/s: 0.26 rad/s).
  VelocityCommand turn;
  turn.velocity_ned << 0.0, 22.0, 0.0;
  turn.yaw_rate_rad_s = 0.1;
  cl.fc.set_velocity(turn);
  cl.run(5.0);
  const double c1 = loop::course_of(cl.state());
  for (int k = 0; k < 100; ++k) {
    cl.fc.set_velocity(turn);  // a service repeats its command: that must not undo the turn
    cl.run(0.1);
  }
  const double turned = loop::wrap(loop::course_of(cl.state()) - c1);
  std::printf("FW yaw rate: %.3f rad/s of course for 0.1 commanded\n", turned / 10.0);
  EXPECT_NEAR(turned / 10.0, 0.1, 0.01);
}

TEST(ControlFwModes, HoldLoitersOnTheConfiguredCircleAtTheAltitude) {
  ClosedLoop cl(loop::hover_state(-60.0));
  loop::start_transition(cl);
  loop::wait_fixed_wing(cl);
  cl.run(0.1);
  const FwSetpoint sp = cl.fc.status().fw_setpoint;
  ASSERT_EQ(sp.kind, FwPathKind::kLoiter);
  const double radius = cl.fc.gains().fw.navigation.loiter_radius_m;
  EXPECT_EQ(sp.radius_m, radius);
  // Centred where fixed wing was reached (the hold is re-anchored there: the vehicle cannot stop).
  EXPECT_LT((sp.point - cl.state().position_ned.head<2>()).norm(), 5.0);
  cl.run(45.0);  // capture from the centre: out across the circle and back onto it
  double r_min = 1e9, r_max = 0.0, alt_err = 0.0, turned = 0.0, status_err = 0.0;
  double last =
      std::atan2(cl.state().position_ned.y() - sp.point.y(), cl.state().position_ned.x() - sp.point.x());
  double seconds = 0.0;
  while (turned < 2.0 * kPi && seconds < 80.0) {
    cl.run(0.1);
    seconds += 0.1;
    const VehicleState s = cl.state();
    const Eigen::Vector2d rel = s.position_ned.head<2>() - sp.point;
    const double a = std::atan2(rel.y(), rel.x());
    turned += loop::wrap(a - last);
    last = a;
    r_min = std::min(r_min, rel.norm());
    r_max = std::max(r_max, rel.norm());
    alt_err = std::max(alt_err, std::fabs(-s.position_ned.z() - sp.altitude_m));
    status_err = std::max(status_err, std::fabs(cl.fc.status().cross_track_m - (rel.norm() - radius)));
  }
  std::printf(
      "FW hold: one circle in %.1f s, radius %.2f .. %.2f m (configured %.0f), altitude within %.2f m\n",
      seconds, r_min, r_max, radius, alt_err);
  EXPECT_GT(turned, 2.0 * kPi - 0.01);  // clockwise (the configured direction) seen from above
  // One circle at 25 m/s is 2 pi R / V = 38 s.
  EXPECT_NEAR(seconds, 2.0 * kPi * radius / 25.0, 3.0);
  // 2 % of the radius: what a 1 deg bank error makes of the 23 deg the circle needs.
  EXPECT_GT(r_min, radius - 3.0);
  EXPECT_LT(r_max, radius + 3.0);
  EXPECT_LT(alt_err, 2.0);
  // Status reports the circle's cross-track (of the state one 4 ms frame earlier: 25 m/s x 4 ms = 0.1 m).
  EXPECT_LT(status_err, 0.1);
}

TEST(ControlFwModes, WaypointsAreFlownInOrderAlongTheLegsThenLoiterAtTheLast) {
  ClosedLoop cl(loop::hover_state(-60.0));
  loop::start_transition(cl);
  loop::wait_fixed_wing(cl);
  const Eigen::Vector3d p = cl.state().position_ned;
  WaypointCommand w;
  w.waypoints_ned = {p + Eigen::Vector3d(500, 0, 0), p + Eigen::Vector3d(500, 500, -10),
                     p + Eigen::Vector3d(0, 500, -10)};
  cl.fc.follow_waypoints(w);
  std::vector<double> closest(3, 1e9);
  std::size_t last_index = 0;
  bool in_order = true;
  double leg_xt = 0.0, status_err = 0.0;
  cl.run(150.0, [&](const VehicleState& s) {
    const auto& st = cl.fc.status();
    if (st.waypoint_index != last_index && st.waypoint_index != last_index + 1) in_order = false;
    last_index = st.waypoint_index;
    for (std::size_t i = 0; i < 3; ++i)
      closest[i] = std::min(closest[i], (s.position_ned - w.waypoints_ned[i]).head<2>().norm());
    // The last 200 m of each leg after the first (the corner captured): distance from the line between them.
    if (st.fw_setpoint.kind == FwPathKind::kLine && st.waypoint_index > 0) {
      const Eigen::Vector2d a = w.waypoints_ned[st.waypoint_index - 1].head<2>();
      const Eigen::Vector2d b = w.waypoints_ned[st.waypoint_index].head<2>();
      const Eigen::Vector2d d = (b - a).normalized();
      const Eigen::Vector2d rel = s.position_ned.head<2>() - a;
      if (d.dot(rel) > 300.0) {
        const double xt = d.x() * rel.y() - d.y() * rel.x();
        leg_xt = std::max(leg_xt, std::fabs(xt));
        status_err = std::max(status_err, std::fabs(st.cross_track_m - xt));
      }
    }
  });
  const VehicleState s = cl.state();
  const auto& st = cl.fc.status();
  const double accept = l1_distance(cl.fc.gains(), 25.0);
  std::printf(
      "FW waypoints: closest %.1f / %.1f / %.1f m (acceptance %.1f m), leg cross-track %.2f m, final index "
      "%zu, loiter radius now %.1f m, altitude %.2f m\n",
      closest[0], closest[1], closest[2], accept, leg_xt, st.waypoint_index,
      (s.position_ned - w.waypoints_ned[2]).head<2>().norm(), -s.position_ned.z());
  EXPECT_TRUE(in_order);
  EXPECT_EQ(st.waypoint_index, 2u);
  for (double c : closest) EXPECT_LT(c, accept + 5.0);  // each reached (switched within the L1 distance)
  // 300 m (12 s) after a corner flown at the roll limit the L1 capture (period 15 s, damping 0.75) has taken
  // the ~40 m corner overshoot below 3 m.
  EXPECT_LT(leg_xt, 3.0);
  EXPECT_LT(status_err, 0.1);  // the reported cross-track is the leg's (one 4 ms frame earlier)
  EXPECT_EQ(st.fw_setpoint.kind, FwPathKind::kLoiter);
  EXPECT_TRUE(st.fw_setpoint.point.isApprox(w.waypoints_ned[2].head<2>()));
  EXPECT_NEAR((s.position_ned - w.waypoints_ned[2]).head<2>().norm(),
              cl.fc.gains().fw.navigation.loiter_radius_m, 5.0);
  EXPECT_NEAR(-s.position_ned.z(), -w.waypoints_ned[2].z(), 2.0);
}

TEST(ControlFwModes, PositionFliesTheLineThenLoitersAndOffboardFollowsTheSameRules) {
  ClosedLoop cl(loop::hover_state(-60.0));
  loop::start_transition(cl);
  loop::wait_fixed_wing(cl);
  const Eigen::Vector3d target = cl.state().position_ned + Eigen::Vector3d(0.0, 800.0, -5.0);
  PositionCommand c;
  c.position_ned = target;
  cl.fc.go_to(c);
  cl.run(0.1);
  EXPECT_EQ(cl.fc.status().fw_setpoint.kind, FwPathKind::kLine);
  EXPECT_NEAR(cl.fc.status().fw_setpoint.course_rad, kPi / 2, 0.02);  // from where it was given to the point
  cl.run(110.0);
  VehicleState s = cl.state();
  std::printf("FW position: %.1f m from the point (loiter radius %.0f), altitude %.2f for %.2f m\n",
              (s.position_ned - target).head<2>().norm(), cl.fc.gains().fw.navigation.loiter_radius_m,
              -s.position_ned.z(), -target.z());
  EXPECT_EQ(cl.fc.status().fw_setpoint.kind, FwPathKind::kLoiter);
  EXPECT_NEAR((s.position_ned - target).head<2>().norm(), cl.fc.gains().fw.navigation.loiter_radius_m, 5.0);
  EXPECT_NEAR(-s.position_ned.z(), -target.z(), 2.0);

  // Offboard velocity only: as velocity mode (course south).
  cl.fc.set_offboard(apply_type_mask(type_mask::kVelocityOnly, Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d(-24.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.0, 0.0));
  cl.run(30.0);
  s = cl.state();
  EXPECT_LT(std::fabs(loop::wrap(loop::course_of(s) - kPi)), 2.0 / 57.3);
  EXPECT_NEAR(s.airspeed(), 24.0, 1.0);
  // Offboard position: the line to it (a new target), as go_to.
  const Eigen::Vector3d p2 = s.position_ned + Eigen::Vector3d(-300.0, 300.0, 0.0);
  cl.fc.set_offboard(apply_type_mask(type_mask::kPositionOnly, p2, Eigen::Vector3d::Zero(),
                                     Eigen::Vector3d::Zero(), 0.0, 0.0));
  cl.run(0.1);
  EXPECT_EQ(cl.fc.status().fw_setpoint.kind, FwPathKind::kLine);
  EXPECT_NEAR(cl.fc.status().fw_setpoint.course_rad, 3.0 * kPi / 4, 0.02);
}

TEST(ControlFwModes, TakeoffIsRefusedOnTheWing) {
  ClosedLoop cl(loop::hover_state(-60.0));
  loop::start_transition(cl);
  cl.run(1.0);
  EXPECT_THROW(cl.fc.takeoff(20.0), CommandError);  // in the transition
  loop::wait_fixed_wing(cl);
  try {
    cl.fc.takeoff(20.0);
    FAIL() << "takeoff accepted in fixed wing";
  } catch (const CommandError& e) {
    EXPECT_NE(std::string(e.what()).find("FW"), std::string::npos) << e.what();
  }
  EXPECT_EQ(cl.fc.status().mode, FlightMode::kHold);  // the refused command changed nothing
}

}  // namespace
