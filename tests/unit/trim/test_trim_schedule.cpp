// Transition trims: the free-tilt sweep point at 7.5 m/s (its optimum rides the lift maximum, a kink of the
// linear AeroDB) converges, and the scheduled-tilt sweep a flight controller would use converges at every
// speed from 0 to 25 m/s or says plainly where it does not.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "vdt/trim/tilt_schedule.hpp"
#include "vdt/trim/trim.hpp"
#include "vdt/vehicle/aerodb_location.hpp"

namespace {

using namespace vdt;
constexpr double kDeg = std::numbers::pi / 180.0;

const std::shared_ptr<const aero::AeroDb>& db() {
  static const auto instance = vehicle::load_default_kp2_aerodb();
  return instance;
}

void expect_trimmed(const trim::TrimResult& r, double v) {
  ASSERT_TRUE(r.ok()) << v << " m/s: " << trim::name(r.status) << ": " << r.reason;
  EXPECT_LT(r.residual, 1e-6) << v << " m/s";
  for (double a : r.accelerations) EXPECT_LT(std::fabs(a), 1e-6) << v << " m/s";
  EXPECT_LE(r.actuator_residual, 1e-8) << v << " m/s";
}

TEST(TiltSchedule, ParsesDegreesAndInterpolatesLinearly) {
  const trim::TiltSchedule s = trim::parse_tilt_schedule("0:90, 10:60\n# comment\n20:0");
  ASSERT_EQ(s.airspeeds_mps().size(), 3u);
  EXPECT_DOUBLE_EQ(s.tilt_at(0.0), std::numbers::pi / 2);
  EXPECT_NEAR(s.tilt_at(5.0), 75.0 * kDeg, 1e-12);
  EXPECT_NEAR(s.tilt_at(15.0), 30.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(s.tilt_at(40.0), 0.0);  // held beyond the last point
}

TEST(TiltSchedule, RejectsBadTextNamingWhere) {
  auto message = [](const char* text) {
    try {
      trim::parse_tilt_schedule(text, "test");
    } catch (const trim::TiltScheduleError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("0:90, 5").find("item 2"), std::string::npos) << message("0:90, 5");
  EXPECT_NE(message("0:90\n5:abc").find("line 2"), std::string::npos) << message("0:90\n5:abc");
  EXPECT_NE(message("5:90, 5:80").find("strictly increasing"), std::string::npos);
  EXPECT_NE(message("0:95").find("[0, 90]"), std::string::npos);
  EXPECT_NE(message("# nothing").find("no airspeed"), std::string::npos);
  EXPECT_THROW(trim::load_tilt_schedule_file("/nonexistent/schedule.txt"), trim::TiltScheduleError);
}

TEST(TiltSchedule, LoadsAFile) {
  const std::string path = std::string(VDT_BINARY_DIR) + "/test_trim_schedule.txt";
  {
    std::ofstream f(path);
    f << "# V m/s : tilt deg\n0:90\n12.5:50   25:0\n";
  }
  const trim::TiltSchedule s = trim::load_tilt_schedule_file(path);
  EXPECT_NEAR(s.tilt_at(12.5), 50.0 * kDeg, 1e-12);
  std::remove(path.c_str());
}

TEST(TrimTransition, FreeTiltConvergesAtSevenAndAHalfMetresPerSecond) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  // Warm-started from 5 m/s as in kp2-trim's sweep, and cold.
  const auto sweep = trim::trim_sweep(model, {5.0, 7.5}, trim::TrimRequest{});
  expect_trimmed(sweep[1], 7.5);
  trim::TrimRequest cold;
  cold.airspeed_mps = 7.5;
  const trim::TrimResult r = trim::trim(model, cold);
  expect_trimmed(r, 7.5);
  // Between the neighbours' power (hover-like 5 m/s and wing-borne 10 m/s) and on the wing's lift maximum.
  EXPECT_LT(r.bus_power_w, sweep[0].bus_power_w);
  EXPECT_NEAR(r.alpha_rad, 10.0 * kDeg, 0.5 * kDeg);
  EXPECT_GT(r.tilt_rad[0], 45.0 * kDeg);
}

TEST(TrimTransition, ScheduledTiltSweepConvergesFromHoverToCruise) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  const trim::TiltSchedule schedule = trim::default_kp2_tilt_schedule();
  std::vector<double> speeds;
  for (int i = 0; i <= 10; ++i) speeds.push_back(2.5 * i);
  const auto results = trim::trim_scheduled_sweep(model, speeds, schedule, trim::TrimRequest{});
  ASSERT_EQ(results.size(), speeds.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    expect_trimmed(r, speeds[i]);
    EXPECT_NEAR(r.tilt_rad[0], schedule.tilt_at(speeds[i]), 1e-12);  // the tilt is the schedule's, not solved
    EXPECT_NEAR(r.tilt_rad[1], r.tilt_rad[0], 1e-12);
    std::printf("scheduled %5.1f m/s: tilt %5.1f deg, pitch %5.2f deg, P %5.0f W\n", speeds[i],
                r.tilt_rad[0] / kDeg, r.pitch_rad / kDeg, r.bus_power_w);
  }
  // Airplane mode at 25 m/s on the low-alpha branch: rear rotors stopped, near zero alpha (kp2.md design).
  EXPECT_LT(results.back().throttle[propulsion::kRearLeft], 0.05);
  EXPECT_LT(std::fabs(results.back().alpha_rad), 2.0 * kDeg);
}

TEST(TrimTransition, AnImpossibleScheduleIsReportedNotTrimmed) {
  vehicle::Kp2Model model(vehicle::Kp2Parameters{}, db());
  // Front rotors pointing forward at hover: only the rear pair could lift, and it cannot balance in pitch.
  const trim::TiltSchedule forward = trim::parse_tilt_schedule("0:0");
  const auto results = trim::trim_scheduled_sweep(model, {0.0}, forward, trim::TrimRequest{});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_FALSE(results[0].ok());
  EXPECT_NE(results[0].status, trim::TrimStatus::kConverged);
  EXPECT_GT(std::max(results[0].residual, results[0].actuator_residual), 1e-3);
  EXPECT_FALSE(results[0].reason.empty());
}

}  // namespace
