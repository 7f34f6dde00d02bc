// SetpointShaper: the firmware envelope is never exceeded (checked on the float values that go on the wire),
// a value exactly at a limit passes unchanged, non-finite twin states give no setpoint, masks and frames.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "vdt/d2p/setpoint_shaper.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace d2p = vdt::d2p;
namespace mav = vdt::mavlink;

namespace {

d2p::TwinSample twin_at(Eigen::Vector3d p, Eigen::Vector3d v, double yaw = 0.0) {
  d2p::TwinSample t;
  t.stamp_ns = 42;
  t.position_ned_m = p;
  t.velocity_ned_mps = v;
  t.yaw_rad = yaw;
  return t;
}

double horizontal(const Eigen::Vector3f& v) { return std::hypot(double{v.x()}, double{v.y()}); }

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

}  // namespace

TEST(D2pShaper, DefaultMaskIsPositionVelocityYawInLocalNed) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::position_velocity_yaw);
  const auto r = s.shape(twin_at({1, 2, -3}, {0.5, -0.5, -0.2}, 0.3), {10, 20, 0}, Eigen::Vector3d(11, 22, -3));
  ASSERT_TRUE(r.setpoint);
  EXPECT_EQ(r.setpoint->type_mask, 0x09C0);
  EXPECT_EQ(r.setpoint->coordinate_frame, 1);
  EXPECT_FLOAT_EQ(r.setpoint->position_ned_m.x(), 11.0F) << "mapped with the offset";
  EXPECT_FLOAT_EQ(r.setpoint->position_ned_m.y(), 22.0F);
  EXPECT_FLOAT_EQ(r.setpoint->position_ned_m.z(), -3.0F);
  EXPECT_FLOAT_EQ(r.setpoint->velocity_ned_mps.x(), 0.5F);
  EXPECT_FLOAT_EQ(r.setpoint->yaw_rad, 0.3F);
  EXPECT_FALSE(r.setpoint->clamped);
  EXPECT_EQ(r.setpoint->twin_stamp_ns, 42);

  const auto m = d2p::to_mavlink(*r.setpoint, 1234, 1, 1);
  const mav::Frame f = mav::Sender(255, 190).encode(m);
  const auto back = mav::decode<mav::SetPositionTargetLocalNed>(f);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->type_mask, 0x09C0);
  EXPECT_EQ(back->coordinate_frame, mav::MavFrame::local_ned);
  EXPECT_EQ(back->target_system, 1);
  EXPECT_EQ(back->time_boot_ms, 1234u);
  EXPECT_FLOAT_EQ(back->x, 11.0F);
  EXPECT_FLOAT_EQ(back->vy, -0.5F);
}

TEST(D2pShaper, VelocityMaskNeedsNoAircraftPositionAndSendsNoPosition) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::velocity_yaw);
  const auto r = s.shape(twin_at({100, 200, -30}, {1, 1, 0}), kZero, std::nullopt);
  ASSERT_TRUE(r.setpoint);
  EXPECT_EQ(r.setpoint->type_mask, 0x09C7);
  EXPECT_EQ(r.setpoint->position_ned_m, Eigen::Vector3f::Zero());
  EXPECT_FLOAT_EQ(r.setpoint->velocity_ned_mps.x(), 1.0F);

  d2p::SetpointShaper pos(d2p::FirmwareLimits{}, d2p::masks::position_yaw);
  const auto p = pos.shape(twin_at({1, 1, -1}, {2, 0, 0}), kZero, Eigen::Vector3d(0, 0, 0));
  ASSERT_TRUE(p.setpoint);
  EXPECT_EQ(p.setpoint->velocity_ned_mps, Eigen::Vector3f::Zero()) << "0x09F8 ignores velocity";
}

TEST(D2pShaper, PositionMaskWithoutAircraftPositionGivesNoSetpoint) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::position_velocity_yaw);
  const auto r = s.shape(twin_at({1, 2, 3}, {0, 0, 0}), kZero, std::nullopt);
  EXPECT_FALSE(r.setpoint);
  EXPECT_EQ(r.refusal, d2p::ShapeRefusal::aircraft_position_unknown);
}

TEST(D2pShaper, RejectsMasksAndLimitsItDoesNotSupport) {
  EXPECT_THROW(d2p::SetpointShaper(d2p::FirmwareLimits{}, 0x0000), d2p::D2pError) << "FORCE/accel combos";
  EXPECT_THROW(d2p::SetpointShaper(d2p::FirmwareLimits{}, mav::typemask::velocity_yaw_rate), d2p::D2pError);
  d2p::FirmwareLimits bad;
  bad.max_down_speed_mps = 0.0;
  try {
    d2p::SetpointShaper s(bad, d2p::masks::velocity_yaw);
    FAIL() << "a zero limit must be rejected";
  } catch (const d2p::D2pError& e) {
    EXPECT_NE(std::string(e.what()).find("max_down_speed_mps"), std::string::npos) << e.what();
  }
  bad = {};
  bad.max_horizontal_lead_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(d2p::SetpointShaper(bad, d2p::masks::velocity_yaw), d2p::D2pError);
}

TEST(D2pShaper, TenMetresPerSecondIsClampedToThree) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::velocity_yaw);
  const auto r = s.shape(twin_at(kZero, {10, 0, 0}), kZero, std::nullopt);
  ASSERT_TRUE(r.setpoint);
  EXPECT_EQ(r.setpoint->velocity_ned_mps.x(), 3.0F) << "exactly the limit";
  EXPECT_EQ(r.setpoint->velocity_ned_mps.y(), 0.0F);
  EXPECT_TRUE(r.setpoint->clamped);

  const auto d = s.shape(twin_at(kZero, {7, 7, 0}), kZero, std::nullopt);
  ASSERT_TRUE(d.setpoint);
  EXPECT_LE(horizontal(d.setpoint->velocity_ned_mps), 3.0);
  EXPECT_NEAR(horizontal(d.setpoint->velocity_ned_mps), 3.0, 1e-6);
  EXPECT_FLOAT_EQ(d.setpoint->velocity_ned_mps.x(), d.setpoint->velocity_ned_mps.y()) << "direction kept";
}

TEST(D2pShaper, ValuesExactlyAtTheLimitsPassUnchanged) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::position_velocity_yaw);
  const auto up = s.shape(twin_at({3, 0, -3}, {3, 0, -3}), kZero, Eigen::Vector3d(0, 0, 0));
  ASSERT_TRUE(up.setpoint);
  EXPECT_FALSE(up.setpoint->clamped);
  EXPECT_EQ(up.setpoint->velocity_ned_mps.x(), 3.0F);
  EXPECT_EQ(up.setpoint->velocity_ned_mps.z(), -3.0F);
  EXPECT_EQ(up.setpoint->position_ned_m.x(), 3.0F);
  EXPECT_EQ(up.setpoint->position_ned_m.z(), -3.0F);
  const auto down = s.shape(twin_at({0, 0, 1.5}, {0, 0, 1.5}), kZero, Eigen::Vector3d(0, 0, 0));
  ASSERT_TRUE(down.setpoint);
  EXPECT_FALSE(down.setpoint->clamped);
  EXPECT_EQ(down.setpoint->velocity_ned_mps.z(), 1.5F);
  EXPECT_EQ(down.setpoint->position_ned_m.z(), 1.5F);
}

TEST(D2pShaper, VerticalSpeedsUseTheUpAndDownLimits) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::velocity_yaw);
  const auto climb = s.shape(twin_at(kZero, {0, 0, -8}), kZero, std::nullopt);
  EXPECT_EQ(climb.setpoint->velocity_ned_mps.z(), -3.0F);
  const auto sink = s.shape(twin_at(kZero, {0, 0, 4}), kZero, std::nullopt);
  EXPECT_EQ(sink.setpoint->velocity_ned_mps.z(), 1.5F);
  EXPECT_TRUE(sink.setpoint->clamped);
}

TEST(D2pShaper, PositionLeadIsBoundedFromTheAircraft) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::position_velocity_yaw);
  const Eigen::Vector3d aircraft(100, 50, -20);
  // The twin is 40 m north and 10 m below: the setpoint goes 3 m north, 1.5 m down.
  const auto r = s.shape(twin_at({140, 50, -10}, {0, 0, 0}), kZero, aircraft);
  ASSERT_TRUE(r.setpoint);
  EXPECT_TRUE(r.setpoint->clamped);
  EXPECT_FLOAT_EQ(r.setpoint->position_ned_m.x(), 103.0F);
  EXPECT_FLOAT_EQ(r.setpoint->position_ned_m.y(), 50.0F);
  EXPECT_FLOAT_EQ(r.setpoint->position_ned_m.z(), -18.5F);
}

TEST(D2pShaper, RandomStatesNeverLeaveTheEnvelope) {
  d2p::FirmwareLimits lim;
  lim.max_horizontal_speed_mps = 2.7;  // not representable in float: the wire value must still not exceed it
  lim.max_down_speed_mps = 0.7;
  lim.max_horizontal_lead_m = 2.2;
  lim.max_down_lead_m = 0.9;
  d2p::SetpointShaper s(lim, d2p::masks::position_velocity_yaw);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-500.0, 500.0), vel(-30.0, 30.0), near(-3.0, 3.0);
  int clamped = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d a(pos(rng), pos(rng), pos(rng) * 0.2);
    const Eigen::Vector3d twin_p = i % 2 ? Eigen::Vector3d(a + Eigen::Vector3d(near(rng), near(rng), near(rng)))
                                         : Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
    const auto r = s.shape(twin_at(twin_p, {vel(rng), vel(rng), vel(rng) * 0.3}), kZero, a);
    ASSERT_TRUE(r.setpoint);
    const auto& sp = *r.setpoint;
    clamped += sp.clamped;
    ASSERT_LE(horizontal(sp.velocity_ned_mps), lim.max_horizontal_speed_mps) << i;
    ASSERT_GE(double{sp.velocity_ned_mps.z()}, -lim.max_up_speed_mps) << i;
    ASSERT_LE(double{sp.velocity_ned_mps.z()}, lim.max_down_speed_mps) << i;
    const Eigen::Vector3d lead = sp.position_ned_m.cast<double>() - a;
    ASSERT_LE(lead.head<2>().norm(), lim.max_horizontal_lead_m) << i;
    ASSERT_GE(lead.z(), -lim.max_up_lead_m) << i;
    ASSERT_LE(lead.z(), lim.max_down_lead_m) << i;
  }
  EXPECT_GT(clamped, 10000) << "the sweep must exercise the clamp";
}

TEST(D2pShaper, NonFiniteTwinStatesGiveNoSetpoint) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::position_velocity_yaw);
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    for (int field = 0; field < 7; ++field) {
      d2p::TwinSample t = twin_at({1, 2, 3}, {0.1, 0.2, 0.3}, 0.4);
      if (field < 3) t.position_ned_m[field] = b;
      else if (field < 6) t.velocity_ned_mps[field - 3] = b;
      else t.yaw_rad = b;
      const auto r = s.shape(t, kZero, Eigen::Vector3d(1, 2, 3));
      EXPECT_FALSE(r.setpoint) << "field " << field << " = " << b;
      EXPECT_EQ(r.refusal, d2p::ShapeRefusal::non_finite_twin);
    }
    EXPECT_FALSE(s.shape(twin_at({1, 2, 3}, kZero), Eigen::Vector3d(b, 0, 0), Eigen::Vector3d(1, 2, 3)).setpoint);
    EXPECT_FALSE(s.shape(twin_at({1, 2, 3}, kZero), kZero, Eigen::Vector3d(0, b, 0)).setpoint);
  }
}

TEST(D2pShaper, YawIsWrapped) {
  d2p::SetpointShaper s(d2p::FirmwareLimits{}, d2p::masks::velocity_yaw);
  const auto r = s.shape(twin_at(kZero, kZero, 3.0 * M_PI / 2.0), kZero, std::nullopt);
  EXPECT_NEAR(r.setpoint->yaw_rad, -M_PI / 2.0, 1e-6);
  EXPECT_NEAR(d2p::yaw_of(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()))), 0.7, 1e-12);
}
