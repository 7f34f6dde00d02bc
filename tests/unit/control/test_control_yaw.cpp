// Closed loop with the full KP-2 model in hover: yaw authority with and without the differential front tilt.
// The rotors' reaction torque alone gives ~1.5-2.5 N m; the tilt adds the front thrust's lever (up to
// 0.45 m x 29 N x 10 deg = 2.3 N m), stepping in where the rotor speeds run out.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "closed_loop.hpp"
#include "vdt/control/control_math.hpp"

namespace {

using namespace vdt;
using namespace vdt::control;
using loop::ClosedLoop;

struct YawRun {
  double settle_s = -1.0;    // heading within 3 deg for good (step)
  double saturated_s = 0.0;  // time the allocator could not give the yaw moment asked for
  double max_heading_err = 0.0;
  double max_tilt_diff = 0.0;  // |left - right|, measured
  double max_position_err = 0.0;
  double final_yaw_shortfall_nm = 0.0;
};

ControlGains with_tilt(double differential_tilt_max_rad) {
  ControlGains g;
  g.allocation.differential_tilt_max_rad = differential_tilt_max_rad;
  return g;
}

// Records the run after `skip_s` (the start-up transient) for `seconds`.
void record(ClosedLoop& cl, double target_yaw, double skip_s, double seconds, YawRun& r) {
  cl.run(skip_s);
  const Eigen::Vector3d p0 = cl.state().position_ned;
  const double t0 = cl.sim.time();
  cl.run(seconds, [&](const VehicleState& s) {
    const double err = std::fabs(wrap_pi(s.yaw() - target_yaw));
    r.max_heading_err = std::max(r.max_heading_err, err);
    if (err > 3.0 / 57.3)
      r.settle_s = -1.0;
    else if (r.settle_s < 0.0)
      r.settle_s = s.time_s - t0;
    const auto& a = cl.fc.status().allocation;
    if (a.saturation.positive[2] || a.saturation.negative[2]) r.saturated_s += cl.dt;
    r.max_tilt_diff = std::max(r.max_tilt_diff, std::fabs(s.tilt_rad[0] - s.tilt_rad[1]));
    r.max_position_err = std::max(r.max_position_err, (s.position_ned - p0).norm());
  });
  const auto& a = cl.fc.status().allocation;
  r.final_yaw_shortfall_nm = std::fabs(a.demanded[2] - a.achieved[2]);
}

// 8 m/s of steady wind from the south-east on a vehicle holding north: the box wing's side area behind the CG
// weathervanes it with more than the rotors' reaction torque can hold (two rotors at full throttle).
YawRun quartering_wind(double differential_tilt_max_rad) {
  vehicle::SimulatorOptions opt;
  dynamics::WindOptions wind;
  wind.steady_ned =
      Eigen::Vector3d(8.0 / std::numbers::sqrt2, -8.0 / std::numbers::sqrt2, 0.0);  // toward north-west
  opt.wind = wind;
  ClosedLoop cl(loop::hover_state(-20.0), opt, with_tilt(differential_tilt_max_rad));
  cl.fc.start_airborne();
  YawRun r;
  record(cl, cl.state().yaw(), 10.0, 20.0, r);
  return r;
}

TEST(ControlYaw, DifferentialTiltHoldsTheHeadingWhereTheReactionTorqueSaturates) {
  const double tilt_max = ControlGains{}.allocation.differential_tilt_max_rad;
  ASSERT_GT(tilt_max, 0.0);
  const YawRun with = quartering_wind(tilt_max);
  const YawRun without = quartering_wind(0.0);
  std::printf(
      "8 m/s quartering wind, 20 s: with differential tilt heading within %.2f deg, yaw saturated %.2f s, "
      "shortfall %.3f N m, tilt difference %.1f deg, position within %.2f m; without: heading %.1f deg, "
      "saturated %.2f s, shortfall %.2f N m\n",
      with.max_heading_err * 57.3, with.saturated_s, with.final_yaw_shortfall_nm, with.max_tilt_diff * 57.3,
      with.max_position_err, without.max_heading_err * 57.3, without.saturated_s,
      without.final_yaw_shortfall_nm);
  // Without the tilt the yaw moment is short all along and the heading is lost to the wind.
  EXPECT_GT(without.saturated_s, 15.0);
  EXPECT_GT(without.max_heading_err, 30.0 / 57.3);
  // With it the moment asked for is given (no saturation once the servos are out) and the heading holds.
  EXPECT_LT(with.saturated_s, 0.5);
  EXPECT_LT(with.final_yaw_shortfall_nm, 0.01);
  EXPECT_LT(with.max_heading_err, 3.0 / 57.3);
  EXPECT_LE(with.max_tilt_diff, tilt_max + 1e-3);  // the configured limit holds
  EXPECT_LT(with.max_position_err, 0.3);           // the tilted rotor's forward force is held off
  EXPECT_LT(without.max_tilt_diff, 1e-9);          // off means off
}

// A 90 deg heading command in calm air (approached at the 45 deg/s yaw-rate limit): the rotors saturate in
// the spin-up and the stop; the tilt takes part of that, so the turn is at least as quick with less
// saturation.
TEST(ControlYaw, DifferentialTiltShortensTheYawSaturationOfAHeadingStep) {
  auto step = [](double tilt_max) {
    ClosedLoop cl(loop::hover_state(-20.0), {}, with_tilt(tilt_max));
    cl.fc.start_airborne();
    cl.run(2.0);
    const double target = wrap_pi(cl.state().yaw() + std::numbers::pi / 2);
    VelocityCommand c;
    c.yaw_rad = target;
    cl.fc.set_velocity(c);
    YawRun r;
    record(cl, target, 0.0, 10.0, r);
    return r;
  };
  const YawRun with = step(ControlGains{}.allocation.differential_tilt_max_rad);
  const YawRun without = step(0.0);
  std::printf(
      "90 deg heading step: with differential tilt settled in %.2f s, yaw saturated %.2f s, tilt difference "
      "%.1f deg; without: %.2f s, saturated %.2f s\n",
      with.settle_s, with.saturated_s, with.max_tilt_diff * 57.3, without.settle_s, without.saturated_s);
  ASSERT_GT(with.settle_s, 0.0);
  ASSERT_GT(without.settle_s, 0.0);
  EXPECT_LE(with.settle_s, without.settle_s);
  EXPECT_LT(with.saturated_s, 0.85 * without.saturated_s);
  EXPECT_LT(with.max_position_err, 0.1);
}

}  // namespace
