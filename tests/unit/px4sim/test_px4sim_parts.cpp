// The small parts of the stand-in: PX4 parameters from YAML, the transport delay line, seeded sensor noise.
#include <gtest/gtest.h>

#include <cmath>

#include "vdt/config/config.hpp"
#include "vdt/px4sim/delay_line.hpp"
#include "vdt/px4sim/errors.hpp"
#include "vdt/px4sim/params.hpp"
#include "vdt/px4sim/sensor_noise.hpp"

namespace vdt::px4sim {
namespace {

TEST(Px4SimParams, ReadByPx4NamesWithRangesChecked) {
  auto doc = config::Document::parse("px4:\n  COM_OF_LOSS_T: 2.5\n  COM_OBL_RC_ACT: land\n  MPC_XY_VEL_MAX: 5\n",
                                     "test.yaml");
  const Px4Params p = load_px4_params(doc.root().child("px4"));
  EXPECT_DOUBLE_EQ(p.of_loss_timeout_s, 2.5);
  EXPECT_EQ(p.of_loss_action, OffboardLossAction::kLand);
  EXPECT_DOUBLE_EQ(p.xy_vel_max_mps, 5.0);
  EXPECT_DOUBLE_EQ(p.disarm_land_s, 2.0);  // untouched default
  EXPECT_NO_THROW(doc.reject_unknown_keys());
  for (const char* bad : {"px4:\n  COM_OF_LOSS_T: 100\n", "px4:\n  COM_OBL_RC_ACT: terminate\n",
                          "px4:\n  MPC_Z_VEL_MAX_DN: -1\n", "px4:\n  MAV_SYS_ID: 0\n"}) {
    auto d = config::Document::parse(bad, "bad.yaml");
    try {
      (void)load_px4_params(d.root().child("px4"));
      ADD_FAILURE() << bad;
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.file(), "bad.yaml");
      EXPECT_EQ(e.line(), 2) << e.what();
    }
  }
  auto typo = config::Document::parse("px4:\n  COM_OF_LOSS: 1\n", "typo.yaml");
  (void)load_px4_params(typo.root().child("px4"));
  EXPECT_THROW(typo.reject_unknown_keys(), config::ConfigError);
}

TEST(Px4SimDelayLine, ReleasesAfterTheDelayInOrder) {
  DelayLine<int> d(0.02);
  d.push(0.0, 1);
  d.push(0.004, 2);
  d.push(0.008, 3);
  EXPECT_FALSE(d.pop_due(0.019).has_value());
  EXPECT_EQ(d.pop_due(0.020), 1);
  EXPECT_FALSE(d.pop_due(0.023).has_value());
  EXPECT_EQ(d.latest_due(0.030), 3);  // 2 and 3 due: the newest wins, 2 is dropped
  EXPECT_EQ(d.size(), 0U);
  DelayLine<int> none(0.0);
  none.push(1.0, 7);
  EXPECT_EQ(none.pop_due(1.0), 7);
}

TEST(Px4SimNoise, SeededAndOfTheConfiguredSize) {
  SensorNoiseParams p;
  p.position_m = 0.5;
  p.seed = 42;
  SensorNoise a(p), b(p);
  VehicleSnapshot s;
  s.position_ned = Eigen::Vector3d(1.0, 2.0, 3.0);
  double sum = 0.0, sum2 = 0.0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const VehicleSnapshot x = a.apply(s);
    const VehicleSnapshot y = b.apply(s);
    ASSERT_EQ(x.position_ned, y.position_ned);  // same seed, same sequence
    const double e = x.position_ned.x() - 1.0;
    sum += e;
    sum2 += e * e;
    EXPECT_EQ(x.velocity_ned, s.velocity_ned);  // zero sigma: untouched
  }
  EXPECT_NEAR(sum / kN, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / kN), 0.5, 0.02);
  p.seed = 43;
  SensorNoise c(p);
  EXPECT_NE(c.apply(s).position_ned, SensorNoise(SensorNoiseParams{0.5, 0, 0, 0, 0, 0, 42}).apply(s).position_ned);
  p.velocity_mps = -0.1;
  EXPECT_THROW(SensorNoise{p}, Px4ParameterError);
}

}  // namespace
}  // namespace vdt::px4sim
