#include <gtest/gtest.h>

#include "vdt/dynamics/atmosphere.hpp"
#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {
namespace {

// U.S. Standard Atmosphere 1976 tables (= ISA below 32 km), by geometric altitude.
struct Row {
  double h, t, p, rho, a;
};
constexpr Row kTable[] = {
    {0.0, 288.150, 101325.0, 1.2250, 340.294},
    {5000.0, 255.676, 54048.3, 0.73643, 320.545},
    {11000.0, 216.774, 22699.9, 0.36480, 295.154},
    {20000.0, 216.650, 5529.30, 0.088910, 295.069},
};

TEST(DynamicsAtmosphere, MatchesTheStandardTable) {
  const Atmosphere isa;
  for (const Row& r : kTable) {
    const AtmosphereState s = isa.at_altitude(r.h);
    EXPECT_NEAR(s.temperature, r.t, 0.01) << r.h;
    EXPECT_NEAR(s.pressure / r.p, 1.0, 2e-4) << r.h;
    EXPECT_NEAR(s.density / r.rho, 1.0, 2e-4) << r.h;
    EXPECT_NEAR(s.speed_of_sound, r.a, 0.02) << r.h;
  }
}

TEST(DynamicsAtmosphere, AltitudeIsOriginMinusZNed) {
  const Atmosphere field(AtmosphereOptions{1000.0, 0.0});
  const Atmosphere sea;
  EXPECT_DOUBLE_EQ(field.at_ned_z(-4000.0).pressure, sea.at_altitude(5000.0).pressure);
  EXPECT_DOUBLE_EQ(field.at_ned_z(0.0).density, sea.at_altitude(1000.0).density);
}

TEST(DynamicsAtmosphere, IsContinuousAcrossLayerBoundariesAndMonotonic) {
  const Atmosphere isa;
  double previous_p = isa.at_altitude(-1010.0).pressure, previous_rho = isa.at_altitude(-1010.0).density;
  for (double h = -1000.0; h <= 32000.0; h += 10.0) {
    const AtmosphereState s = isa.at_altitude(h);
    ASSERT_LT(s.pressure, previous_p);
    ASSERT_LT(s.density, previous_rho);
    ASSERT_LT(previous_p - s.pressure, 0.002 * previous_p);
    previous_p = s.pressure;
    previous_rho = s.density;
  }
}

TEST(DynamicsAtmosphere, TemperatureOffsetChangesDensityNotPressure) {
  const Atmosphere hot(AtmosphereOptions{0.0, 15.0});
  const AtmosphereState s = hot.at_altitude(0.0);
  EXPECT_DOUBLE_EQ(s.pressure, 101325.0);
  EXPECT_NEAR(s.density, 101325.0 / (287.05 * 303.15), 1e-12);
}

TEST(DynamicsAtmosphere, RejectsAltitudesOutsideTheModel) {
  const Atmosphere isa;
  EXPECT_THROW(isa.at_altitude(40000.0), InvalidParameter);
  EXPECT_THROW(isa.at_altitude(-6000.0), InvalidParameter);
  EXPECT_THROW(Atmosphere(AtmosphereOptions{0.0, 500.0}), InvalidParameter);
}

}  // namespace
}  // namespace vdt::dynamics
