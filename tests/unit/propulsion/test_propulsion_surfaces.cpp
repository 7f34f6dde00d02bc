#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rk4.hpp"
#include "vdt/propulsion/control_surfaces.hpp"
#include "vdt/propulsion/errors.hpp"

namespace vdt::propulsion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const SurfaceRange kRange{-25.0 * kDeg, 25.0 * kDeg};

TEST(PropulsionRuddervator, RoundTripInsideTheFeasibleSet) {
  for (double sign : {1.0, -1.0}) {
    const RuddervatorMixer mixer(kRange, sign);
    for (double e = -20.0; e <= 20.0; e += 2.5) {
      for (double r = -4.0; r <= 4.0; r += 1.0) {
        const MixResult m = mixer.mix({e * kDeg, r * kDeg});
        EXPECT_FALSE(m.elevator_saturated);
        EXPECT_FALSE(m.rudder_saturated);
        const ElevatorRudder back = mixer.unmix(m.surfaces);
        EXPECT_NEAR(back.elevator_rad, e * kDeg, 1e-14);
        EXPECT_NEAR(back.rudder_rad, r * kDeg, 1e-14);
      }
    }
  }
}

TEST(PropulsionRuddervator, SignConventions) {
  const RuddervatorMixer upright(kRange, 1.0);
  const MixResult pitch = upright.mix({10.0 * kDeg, 0.0});  // nose-down: both TE down
  EXPECT_GT(pitch.surfaces.left_rad, 0.0);
  EXPECT_GT(pitch.surfaces.right_rad, 0.0);
  const MixResult yaw = upright.mix({0.0, 10.0 * kDeg});  // nose-left: left TE down, right up
  EXPECT_GT(yaw.surfaces.left_rad, 0.0);
  EXPECT_LT(yaw.surfaces.right_rad, 0.0);
  const RuddervatorMixer inverted(kRange, -1.0);
  EXPECT_LT(inverted.mix({0.0, 10.0 * kDeg}).surfaces.left_rad, 0.0);
}

TEST(PropulsionRuddervator, SaturationKeepsElevatorAndTrimsRudder) {
  const RuddervatorMixer mixer(kRange, 1.0);
  const MixResult m = mixer.mix({20.0 * kDeg, 15.0 * kDeg});
  EXPECT_FALSE(m.elevator_saturated);
  EXPECT_TRUE(m.rudder_saturated);
  EXPECT_NEAR(m.achieved.elevator_rad, 20.0 * kDeg, 1e-15);
  EXPECT_NEAR(m.achieved.rudder_rad, 5.0 * kDeg, 1e-15);  // the travel left above 20 deg
  EXPECT_NEAR(m.surfaces.left_rad, 25.0 * kDeg, 1e-15);
  EXPECT_NEAR(m.surfaces.right_rad, 15.0 * kDeg, 1e-15);
  const ElevatorRudder back = mixer.unmix(m.surfaces);
  EXPECT_NEAR(back.elevator_rad, m.achieved.elevator_rad, 1e-15);
  EXPECT_NEAR(back.rudder_rad, m.achieved.rudder_rad, 1e-15);

  const MixResult over = mixer.mix({-40.0 * kDeg, -3.0 * kDeg});
  EXPECT_TRUE(over.elevator_saturated);
  EXPECT_TRUE(over.rudder_saturated);
  EXPECT_NEAR(over.surfaces.left_rad, -25.0 * kDeg, 1e-15);
  EXPECT_NEAR(over.surfaces.right_rad, -25.0 * kDeg, 1e-15);

  // Every mixed output is inside the surface range, whatever the command.
  for (double e = -60.0; e <= 60.0; e += 7.0) {
    for (double r = -60.0; r <= 60.0; r += 7.0) {
      const MixResult s = mixer.mix({e * kDeg, r * kDeg});
      for (double d : {s.surfaces.left_rad, s.surfaces.right_rad}) {
        EXPECT_GE(d, kRange.min_rad - 1e-15);
        EXPECT_LE(d, kRange.max_rad + 1e-15);
      }
      EXPECT_GE(s.achieved.rudder_rad * r, 0.0);  // never reversed, only reduced
      EXPECT_LE(std::abs(s.achieved.rudder_rad), std::abs(r * kDeg) + 1e-15);
    }
  }
}

TEST(PropulsionRuddervator, AsymmetricRangeUsesTheNearerStop) {
  const RuddervatorMixer mixer({-30.0 * kDeg, 20.0 * kDeg}, 1.0);
  const MixResult m = mixer.mix({-25.0 * kDeg, 10.0 * kDeg});
  EXPECT_NEAR(m.achieved.rudder_rad, 5.0 * kDeg, 1e-15);  // -25 is 5 deg from the -30 stop
  EXPECT_NEAR(m.surfaces.right_rad, -30.0 * kDeg, 1e-15);
}

TEST(PropulsionAilerons, AntisymmetricWithSymmetricSaturation) {
  const AileronMixer mixer({-20.0 * kDeg, 25.0 * kDeg});
  const AileronMix m = mixer.mix(10.0 * kDeg);  // left-wing-down roll: right TE down, left TE up
  EXPECT_NEAR(m.surfaces.left_rad, -10.0 * kDeg, 1e-15);
  EXPECT_NEAR(m.surfaces.right_rad, 10.0 * kDeg, 1e-15);
  EXPECT_NEAR(mixer.unmix(m.surfaces), 10.0 * kDeg, 1e-15);
  const AileronMix s = mixer.mix(23.0 * kDeg);
  EXPECT_TRUE(s.saturated);
  EXPECT_NEAR(s.achieved_rad, 20.0 * kDeg, 1e-15);  // limited by the 20 deg TE-up stop
  EXPECT_NEAR(s.surfaces.left_rad + s.surfaces.right_rad, 0.0, 1e-15);
}

TEST(PropulsionControlSurfaces, ServosFollowMixedCommandsWithRateLimit) {
  const ControlSurfaceSystem sys;
  std::array<double, ControlSurfaceSystem::kStates> x{};
  const SurfaceCommand cmd{5.0 * kDeg, 12.0 * kDeg, -4.0 * kDeg};
  const double rate_limit = sys.params().ruddervator_servo.rate_limit_rad_s;
  double max_rate = 0.0;
  const double dt = 1e-4;
  for (int k = 0; k < 5000; ++k) {
    test::rk4Step(x, dt, [&](const std::array<double, 4>& s, std::array<double, 4>& d) {
      SurfaceOutputs o;
      sys.derivatives(s, cmd, d, o);
    });
    std::array<double, 4> d{};
    SurfaceOutputs o;
    sys.derivatives(x, cmd, d, o);
    for (double v : d) max_rate = std::max(max_rate, std::abs(v));
  }
  EXPECT_LE(max_rate, rate_limit + 1e-12);
  const SurfaceCommand eq = sys.equivalent(x);
  EXPECT_NEAR(eq.aileron_rad, cmd.aileron_rad, 1e-6);
  EXPECT_NEAR(eq.elevator_rad, cmd.elevator_rad, 1e-6);
  EXPECT_NEAR(eq.rudder_rad, cmd.rudder_rad, 1e-6);
  EXPECT_NEAR(x[ControlSurfaceSystem::kRuddervatorLeft], 8.0 * kDeg, 1e-6);
  EXPECT_NEAR(x[ControlSurfaceSystem::kRuddervatorRight], 16.0 * kDeg, 1e-6);
}

TEST(PropulsionControlSurfaces, RejectsBadParameters) {
  ControlSurfaceParams p;
  p.ruddervator_servo.time_constant_s = -0.01;
  try {
    const ControlSurfaceSystem sys(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.parameter(), "control_surfaces.ruddervator_servo.time_constant_s");
    EXPECT_EQ(e.value(), -0.01);
  }
  ControlSurfaceParams q;
  q.ruddervator_rudder_sign = 0.5;
  EXPECT_THROW(ControlSurfaceSystem{q}, ParameterError);
  ControlSurfaceParams r;
  r.aileron_servo.min_position_rad = 0.1;  // neutral not reachable
  EXPECT_THROW(ControlSurfaceSystem{r}, ParameterError);
  EXPECT_THROW(RuddervatorMixer(kRange, 2.0), ParameterError);
}

}  // namespace
}  // namespace vdt::propulsion
