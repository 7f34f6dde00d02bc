// vdt report's heading series: a flight that turns through south (+-180) or north (0/360) plots as one
// continuous line, whatever the quaternion's own wrap; two lines of one flight start on the same turn.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "heading_series.hpp"

namespace cli = vdt::cli;

namespace {

vdt::msg::Quaternion yawed(double deg) {
  const double half = deg * std::numbers::pi / 360.0;
  vdt::msg::Quaternion q;
  q.w(std::cos(half));
  q.z(std::sin(half));
  return q;
}

double largest_step(const std::vector<double>& v) {
  double m = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) m = std::max(m, std::abs(v[i] - v[i - 1]));
  return m;
}

}  // namespace

TEST(VdtReportHeading, ATurnThroughSouthHasNoJump) {
  // 170 -> 190 degrees in 1 degree steps: the quaternion's heading wraps from 180 to -179.
  std::vector<double> raw;
  for (int d = 170; d <= 190; ++d) raw.push_back(cli::heading_deg(yawed(d)));
  ASSERT_GT(largest_step(raw), 350.0) << "the raw headings do jump (the test would prove nothing otherwise)";
  const auto h = cli::unwrap_degrees(raw, raw.front());
  ASSERT_EQ(h.size(), raw.size());
  EXPECT_LT(largest_step(h), 1.0 + 1e-6);
  EXPECT_NEAR(h.front(), 170.0, 1e-6);
  EXPECT_NEAR(h.back(), 190.0, 1e-6);
}

TEST(VdtReportHeading, ATurnThroughNorthStaysNearZeroAndCirclesKeepClimbing) {
  std::vector<double> north;
  for (int d = -10; d <= 10; ++d) north.push_back(cli::heading_deg(yawed(d)));
  const auto n = cli::unwrap_degrees(north);
  EXPECT_NEAR(n.front(), -10.0, 1e-6);
  EXPECT_NEAR(n.back(), 10.0, 1e-6);
  EXPECT_LT(largest_step(n), 1.0 + 1e-6);

  // Two full circles to the right, sampled every 20 degrees: the line climbs to 720 without a jump.
  std::vector<double> circles;
  for (int d = 0; d <= 720; d += 20) circles.push_back(cli::heading_deg(yawed(d)));
  const auto c = cli::unwrap_degrees(circles);
  EXPECT_NEAR(c.back(), 720.0, 1e-6);
  for (std::size_t i = 1; i < c.size(); ++i) EXPECT_NEAR(c[i] - c[i - 1], 20.0, 1e-6) << i;
}

TEST(VdtReportHeading, TheSecondLineStartsOnTheFirstOnesTurnAndGapsStayGaps) {
  // The twin starts at 179, the aircraft at -179 (two degrees apart, not 358).
  const auto aircraft = cli::unwrap_degrees(std::vector<double>{-179.0, -178.0}, 179.0);
  EXPECT_NEAR(aircraft[0], 181.0, 1e-9);
  EXPECT_NEAR(aircraft[1], 182.0, 1e-9);
  const auto gap = cli::unwrap_degrees(std::vector<double>{170.0, NAN, -170.0});
  EXPECT_TRUE(std::isnan(gap[1]));
  EXPECT_NEAR(gap[2], 190.0, 1e-9) << "the heading after a gap follows the last finite one";
}
