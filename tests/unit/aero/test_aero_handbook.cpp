#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "vdt/aero/gen/handbook.hpp"

namespace vdt::aero::gen {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(AeroHandbook, HelmboldHasTheTheoreticalLimits) {
  // Infinite aspect ratio: the section slope 2 pi kappa; slender wing (A -> 0): pi A / 2 (Jones).
  EXPECT_NEAR(helmbold_lift_slope(1e7, 0.95, 0.0), 2 * kPi * 0.95, 1e-5);
  EXPECT_NEAR(helmbold_lift_slope(1e-4, 1.0, 0.0) / 1e-4, kPi / 2, 1e-6);
  // Elliptic-wing lifting line for large A: 2 pi A / (A + 2).
  EXPECT_NEAR(helmbold_lift_slope(40.0, 1.0, 0.0), 2 * kPi * 40.0 / 42.0, 0.01);
  // ... and 2 pi A / (A + 4) for the antisymmetric load (the Helmbold form converges to it as 1/A^2).
  EXPECT_NEAR(helmbold_antisymmetric_lift_slope(40.0, 1.0, 0.0), 2 * kPi * 40.0 / 44.0,
              0.01 * 2 * kPi * 40 / 44);
  EXPECT_LT(helmbold_antisymmetric_lift_slope(6.4, 0.95, 0.0), helmbold_lift_slope(6.4, 0.95, 0.0));
  // Compressibility raises the slope, by less than Prandtl-Glauert's 2-D factor for a finite wing.
  const double ratio = helmbold_lift_slope(6.4, 0.95, 0.3) / helmbold_lift_slope(6.4, 0.95, 0.0);
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 1.0 / std::sqrt(1.0 - 0.09));
  EXPECT_THROW((void)helmbold_lift_slope(6.0, 1.0, 0.9), std::invalid_argument);
}

TEST(AeroHandbook, PrandtlBoxWingFactor) {
  EXPECT_NEAR(prandtl_box_wing_factor(0.0), 1.0 / 1.04, 1e-12);
  // A larger gap lowers induced drag, monotonically; at h/b = 0.2 Prandtl's table gives about 0.67.
  EXPECT_LT(prandtl_box_wing_factor(0.2), prandtl_box_wing_factor(0.1));
  EXPECT_NEAR(prandtl_box_wing_factor(0.2), 0.67, 0.02);
}

TEST(AeroHandbook, FlapEffectiveness) {
  EXPECT_NEAR(flap_effectiveness(1.0), 1.0, 1e-12);  // all-moving surface
  EXPECT_NEAR(flap_effectiveness(0.0), 0.0, 1e-12);
  EXPECT_NEAR(flap_effectiveness(0.25), 0.61, 0.02);  // the textbook value for a quarter-chord flap
}

TEST(AeroHandbook, BlendWeightsAndWrapping) {
  EXPECT_NEAR(attached_weight(0.0, -0.3, 0.2, 80.0), 1.0, 1e-3);
  EXPECT_NEAR(attached_weight(0.2, -0.3, 0.2, 80.0), 0.5, 1e-6);
  EXPECT_LT(attached_weight(0.5, -0.3, 0.2, 80.0), 1e-9);
  EXPECT_NEAR(wrap_pi(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(wrap_pi(-kPi), -kPi, 1e-15);
  EXPECT_NEAR(wrap_pi(kPi), -kPi, 1e-15);
  EXPECT_NEAR(turbulent_skin_friction(1e6), 0.455 / std::pow(6.0, 2.58), 1e-15);
  // Raymer's straight-wing Oswald factor: the usual 0.7-0.95 range, falling with aspect ratio.
  for (double a = 4.0; a <= 10.0; a += 1.0) {
    EXPECT_GT(raymer_oswald_straight_wing(a), 0.7);
    EXPECT_LT(raymer_oswald_straight_wing(a), 0.95);
    EXPECT_LT(raymer_oswald_straight_wing(a + 1.0), raymer_oswald_straight_wing(a));
  }
}

}  // namespace
}  // namespace vdt::aero::gen
