// MAVLink signing on the vehicle link: with signing required, unsigned frames are dropped, a signed command
// is obeyed once and its replay is dropped, a wrong key is refused, and the vehicle signs what it sends.
#include <gtest/gtest.h>

#include "harness.hpp"

namespace vdt::px4sim::testing {
namespace {

using ml::MavCmd;
using ml::MavResult;

constexpr std::uint64_t kNowUs = 1'700'000'000'000'000ULL;  // a fixed wall clock for both ends

SigningOptions signing(bool required) {
  SigningOptions o{ml::SigningKey::from_passphrase("kp2 test key"), required, 0, [] { return kNowUs; }};
  return o;
}

ml::Sender signed_gcs(const std::string& passphrase) {
  return ml::Sender(255, 190, ml::Signer(ml::SigningKey::from_passphrase(passphrase), 3, [] { return kNowUs; }));
}

TEST(Px4SimSigning, RequiredSigningRejectsUnsignedAndReplays) {
  Harness h({}, signing(true));
  h.commander.update(ground_state(0.0), 0.01, 0.0);
  // Unsigned: dropped before dispatch, no ack.
  EXPECT_FALSE(h.ack(command(MavCmd::component_arm_disarm, 1.0F), 0.0).has_value());
  EXPECT_EQ(h.node.parser_stats().unsigned_rejected, 1U);
  EXPECT_FALSE(h.commander.armed());
  // Signed with the right key: obeyed and answered with a signed ack.
  ml::Sender gcs = signed_gcs("kp2 test key");
  const ml::Frame arm = gcs.encode(command(MavCmd::component_arm_disarm, 1.0F));
  auto out = h.send_frame(arm, 0.1);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_TRUE(out[0].is_signed());
  EXPECT_TRUE(ml::signature_matches(ml::SigningKey::from_passphrase("kp2 test key"), out[0]));
  ASSERT_EQ(ml::decode<ml::CommandAck>(out[0])->result, MavResult::accepted);
  EXPECT_TRUE(h.commander.armed());
  // Disarm, then replay the captured arm frame byte for byte: dropped as a replay.
  ASSERT_EQ(ml::decode<ml::CommandAck>(h.send_frame(gcs.encode(command(MavCmd::component_arm_disarm, 0.0F)), 0.2)[0])
                ->result,
            MavResult::accepted);
  ASSERT_FALSE(h.commander.armed());
  EXPECT_TRUE(h.send_frame(arm, 0.3).empty());
  EXPECT_EQ(h.node.parser_stats().replay, 1U);
  EXPECT_FALSE(h.commander.armed());
  // A different key: bad signature.
  ml::Sender intruder = signed_gcs("not the key");
  EXPECT_TRUE(h.send_frame(intruder.encode(command(MavCmd::component_arm_disarm, 1.0F)), 0.4).empty());
  EXPECT_EQ(h.node.parser_stats().bad_signature, 1U);
  EXPECT_FALSE(h.commander.armed());
  // Telemetry is signed too.
  for (const auto& f : h.emit(0.5)) EXPECT_TRUE(f.is_signed());
}

TEST(Px4SimSigning, UnsignedSetpointsAreNoProofOfLifeWhenSigningIsRequired) {
  Harness h({}, signing(true));
  h.run(0.0, 1.0, 20.0, true);  // the harness GCS does not sign
  EXPECT_EQ(h.node.counters().setpoints_accepted, 0U);
  ml::Sender gcs = signed_gcs("kp2 test key");
  const auto out = h.send_frame(gcs.encode(ml::make_px4_set_mode(ml::px4_mode::offboard, false, 1, 1)), 1.0);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(ml::decode<ml::CommandAck>(out[0])->result, MavResult::temporarily_rejected);
}

TEST(Px4SimSigning, OptionalSigningAcceptsUnsignedButChecksSigned) {
  Harness h({}, signing(false));
  EXPECT_EQ(h.ack(ml::make_px4_set_mode(ml::px4_mode::auto_loiter, false, 1, 1), 0.0), MavResult::accepted);
  ml::Sender intruder = signed_gcs("not the key");
  EXPECT_TRUE(h.send_frame(intruder.encode(command(MavCmd::nav_land)), 0.1).empty());
  EXPECT_EQ(h.commander.nav_state(), NavState::kLoiter);
}

}  // namespace
}  // namespace vdt::px4sim::testing
