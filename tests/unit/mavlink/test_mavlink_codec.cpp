// Payload codec and framing: round trips of every message, little-endian layout, truncation, MAVLink 1.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "mavlink_test_util.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink {
namespace {

using test::random_message;

template <Message M>
void round_trip_payload_and_frame(std::mt19937_64& rng) {
  SCOPED_TRACE(std::string(M::kName));
  for (int i = 0; i < 200; ++i) {
    const M msg = random_message<M>(rng);
    std::array<std::uint8_t, kMaxPayloadLen> buf{};
    const std::size_t n = encode_payload(msg, buf);
    ASSERT_EQ(n, kLayout<M>.max_length);
    EXPECT_EQ(decode_payload<M>(std::span(buf.data(), n)), msg);

    const FrameHeader header{static_cast<std::uint8_t>(i), 42, 17, 0};
    const Frame frame = encode_frame(msg, header);
    StreamParser parser;
    const auto frames = test::parse_all(parser, frame.bytes());
    ASSERT_EQ(frames.size(), 1U);
    EXPECT_TRUE(frames[0].crc_checked);
    EXPECT_EQ(frames[0].msgid(), M::kId);
    EXPECT_EQ(frames[0].seq(), static_cast<std::uint8_t>(i));
    EXPECT_EQ(frames[0].sysid(), 42);
    EXPECT_EQ(frames[0].compid(), 17);
    const auto decoded = decode<M>(frames[0]);
    ASSERT_TRUE(decoded.has_value());
    EXPECT_EQ(*decoded, msg);
    EXPECT_EQ(parser.stats().errors(), 0U);
  }
}

TEST(MavlinkCodec, EveryMessageRoundTripsWithRandomValues) {
  std::mt19937_64 rng(20240611);
  for_each_message(CommonMessages{}, [&](auto tag) { round_trip_payload_and_frame<decltype(tag)>(rng); });
}

TEST(MavlinkCodec, HeartbeatBytesAreLittleEndianInWireOrder) {
  Heartbeat hb;
  hb.type = MavType::vtol_tiltrotor;
  hb.autopilot = MavAutopilot::px4;
  hb.base_mode = mode_flag::custom_mode_enabled | mode_flag::safety_armed;
  hb.custom_mode = encode_px4_custom_mode(px4_mode::offboard);
  hb.system_status = MavState::active;
  std::array<std::uint8_t, kMaxPayloadLen> buf{};
  ASSERT_EQ(encode_payload(hb, buf), 9U);
  const std::array<std::uint8_t, 9> expected{0x00, 0x00, 0x06, 0x00, 21, 12, 0x81, 4, 3};
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), buf.begin()));
}

TEST(MavlinkCodec, FloatsAndSignedValuesAreLittleEndian) {
  CommandAck ack;
  ack.command = MavCmd::component_arm_disarm;  // 400 = 0x0190
  ack.result = MavResult::denied;
  ack.result_param2 = -2;
  std::array<std::uint8_t, kMaxPayloadLen> buf{};
  encode_payload(ack, buf);
  EXPECT_EQ(buf[0], 0x90);
  EXPECT_EQ(buf[1], 0x01);
  EXPECT_EQ(buf[2], 2);
  EXPECT_EQ(buf[4], 0xFE);
  EXPECT_EQ(buf[7], 0xFF);

  Attitude att;
  att.roll = 1.0F;  // 0x3F800000
  encode_payload(att, buf);
  EXPECT_EQ(buf[4], 0x00);
  EXPECT_EQ(buf[7], 0x3F);
  EXPECT_EQ(buf[6], 0x80);
}

TEST(MavlinkCodec, TruncationRemovesTrailingZerosButNeverTheFirstByte) {
  const std::array<std::uint8_t, 5> all_zero{};
  EXPECT_EQ(truncated_length(all_zero), 1U);
  const std::array<std::uint8_t, 5> tail{1, 0, 2, 0, 0};
  EXPECT_EQ(truncated_length(tail), 3U);
  const std::array<std::uint8_t, 3> full{0, 0, 7};
  EXPECT_EQ(truncated_length(full), 3U);
  EXPECT_EQ(truncated_length(std::span<const std::uint8_t>{}), 0U);

  const Frame zero_hb = encode_frame(Heartbeat{.mavlink_version = 0}, FrameHeader{0, 1, 1, 0});
  EXPECT_EQ(zero_hb.payload_length(), 1);
  EXPECT_EQ(zero_hb.size, kHeaderLenV2 + 1 + kChecksumLen);

  // Only the extension fields are zero: they are cut, and the base fields arrive intact.
  CommandAck ack;
  ack.command = MavCmd::do_set_mode;
  ack.result = MavResult::in_progress;
  const Frame f = encode_frame(ack, FrameHeader{0, 1, 1, 0});
  EXPECT_EQ(f.payload_length(), 3);
  ack.progress = 50;
  EXPECT_EQ(encode_frame(ack, FrameHeader{0, 1, 1, 0}).payload_length(), 4);
}

TEST(MavlinkCodec, ReceiverZeroFillsTruncatedAndAcceptsLengthZeroAndFullLength) {
  CommandLong cmd;
  cmd.command = MavCmd::nav_takeoff;
  cmd.target_system = 1;
  cmd.param1 = 3.5F;
  std::array<std::uint8_t, kMaxPayloadLen> buf{};
  const std::size_t n = encode_payload(cmd, buf);
  StreamParser parser;
  for (const std::size_t len :
       {std::size_t{0}, std::size_t{4}, truncated_length(std::span(buf.data(), n)), n}) {
    SCOPED_TRACE(len);
    Frame f;
    serialize_v2(FrameHeader{1, 1, 1, 0}, CommandLong::kId, kLayout<CommandLong>.crc_extra,
                 std::span(buf.data(), n), nullptr, f);
    // Re-frame with an explicit length: serialize_v2 always truncates, a peer may not.
    std::array<std::uint8_t, kMaxFrameLen> raw{};
    std::copy_n(f.raw.begin(), kHeaderLenV2, raw.begin());
    raw[1] = static_cast<std::uint8_t>(len);
    std::copy_n(buf.begin(), len, raw.begin() + kHeaderLenV2);
    std::uint16_t crc = crc_x25(std::span<const std::uint8_t>(raw.data() + 1, kHeaderLenV2 - 1 + len));
    crc = crc_accumulate(kLayout<CommandLong>.crc_extra, crc);
    raw[kHeaderLenV2 + len] = static_cast<std::uint8_t>(crc);
    raw[kHeaderLenV2 + len + 1] = static_cast<std::uint8_t>(crc >> 8);
    const auto frames = test::parse_all(parser, std::span(raw.data(), kHeaderLenV2 + len + 2));
    ASSERT_EQ(frames.size(), 1U);
    const auto got = decode<CommandLong>(frames[0]);
    ASSERT_TRUE(got.has_value());
    CommandLong expected{};
    std::array<std::uint8_t, kMaxPayloadLen> partial{};
    std::copy_n(buf.begin(), len, partial.begin());
    expected = decode_payload<CommandLong>(std::span(partial.data(), n));
    EXPECT_EQ(*got, expected);
    if (len >= truncated_length(std::span(buf.data(), n))) {
      EXPECT_EQ(*got, cmd);
    }
  }
  EXPECT_EQ(parser.stats().frames, 4U);
  EXPECT_EQ(parser.stats().errors(), 0U);
}

TEST(MavlinkCodec, DecodeIgnoresBytesBeyondTheKnownLength) {
  EXPECT_EQ(decode_payload<ExtendedSysState>(std::array<std::uint8_t, 4>{3, 2, 9, 9}),
            (ExtendedSysState{MavVtolState::mc, MavLandedState::in_air}));
}

TEST(MavlinkCodec, DecodeOfOtherIdIsEmpty) {
  const Frame f = encode_frame(Heartbeat{}, FrameHeader{0, 1, 1, 0});
  EXPECT_FALSE(decode<Attitude>(f).has_value());
  EXPECT_TRUE(decode<Heartbeat>(f).has_value());
}

TEST(MavlinkCodec, V1FramesCarryBaseFieldsAndParse) {
  std::mt19937_64 rng(7);
  const auto ack = random_message<CommandAck>(rng);
  const Frame f = encode_frame_v1(ack, FrameHeader{9, 3, 4, 0});
  EXPECT_EQ(f.raw[0], kStxV1);
  EXPECT_EQ(f.size, kHeaderLenV1 + 3 + kChecksumLen);
  StreamParser parser;
  const auto frames = test::parse_all(parser, f.bytes());
  ASSERT_EQ(frames.size(), 1U);
  EXPECT_EQ(frames[0].version(), Version::v1);
  EXPECT_EQ(frames[0].seq(), 9);
  EXPECT_EQ(frames[0].sysid(), 3);
  EXPECT_EQ(frames[0].compid(), 4);
  const auto got = decode<CommandAck>(frames[0]);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->command, ack.command);
  EXPECT_EQ(got->result, ack.result);
  EXPECT_EQ(got->progress, 0);  // extensions do not exist in MAVLink 1
  EXPECT_EQ(parser.stats().frames_v1, 1U);
  EXPECT_THROW(encode_frame_v1(Odometry{}, FrameHeader{}), MavlinkError);
}

// A hand-assembled v1 HEARTBEAT, so the v1 path is not only checked against our own serializer.
TEST(MavlinkCodec, HandBuiltV1HeartbeatParses) {
  std::vector<std::uint8_t> raw{kStxV1, 9, 5, 1, 1, 0, 0, 0, 6, 0, 2, 12, 0x81, 4, 3};
  std::uint16_t crc = crc_x25(std::span<const std::uint8_t>(raw.data() + 1, raw.size() - 1));
  crc = crc_accumulate(50, crc);
  raw.push_back(static_cast<std::uint8_t>(crc));
  raw.push_back(static_cast<std::uint8_t>(crc >> 8));
  StreamParser parser;
  const auto frames = test::parse_all(parser, raw);
  ASSERT_EQ(frames.size(), 1U);
  const auto hb = decode<Heartbeat>(frames[0]);
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(hb->type, MavType::quadrotor);
  EXPECT_EQ(decode_px4_custom_mode(hb->custom_mode), px4_mode::offboard);
}

TEST(MavlinkCodec, SerializeRejectsOversizedPayloadAndId) {
  std::vector<std::uint8_t> big(256, 1);
  Frame f;
  EXPECT_THROW(serialize_v2(FrameHeader{}, 1, 0, big, nullptr, f), MavlinkError);
  EXPECT_THROW(serialize_v2(FrameHeader{}, 0x1000000, 0, std::span(big.data(), 3), nullptr, f), MavlinkError);
  EXPECT_THROW(serialize_v1(FrameHeader{}, 256, 0, std::span(big.data(), 3), f), MavlinkError);
}

TEST(MavlinkCodec, SenderNumbersFramesAndWrapsAt256) {
  Sender sender(1, 191);
  EXPECT_THROW(Sender(0, 1), MavlinkError);
  EXPECT_THROW(Sender(1, 0), MavlinkError);
  Frame f;
  for (int i = 0; i < 300; ++i) {
    sender.encode(Heartbeat{}, f);
    EXPECT_EQ(f.seq(), static_cast<std::uint8_t>(i));
    EXPECT_EQ(f.sysid(), 1);
    EXPECT_EQ(f.compid(), 191);
    EXPECT_FALSE(f.is_signed());
  }
  EXPECT_EQ(sender.next_sequence(), static_cast<std::uint8_t>(300));
}

TEST(MavlinkCodec, StatustextTextHelpers) {
  Statustext st;
  st.set_text("offboard lost");
  EXPECT_EQ(st.text_view(), "offboard lost");
  const std::string long_text(60, 'x');
  st.set_text(long_text);
  EXPECT_EQ(st.text_view().size(), 50U);  // no terminator when full
  const Frame f = encode_frame(st, FrameHeader{0, 1, 1, 0});
  EXPECT_EQ(f.payload_length(), 51);
}

TEST(MavlinkEnums, TypemaskPresetsHaveThePublishedValues) {
  EXPECT_EQ(typemask::velocity_yaw, 0x09C7);
  EXPECT_EQ(typemask::velocity_yaw_rate, 0x05C7);
  EXPECT_EQ(typemask::position_yaw, 0x09F8);
  EXPECT_EQ(typemask::position_velocity_yaw, 0x09C0);
  EXPECT_TRUE(is_vtol(MavType::vtol_tiltrotor));
  EXPECT_FALSE(is_vtol(MavType::quadrotor));
  EXPECT_FALSE(is_vtol(MavType::onboard_controller));
}

TEST(MavlinkPx4Mode, CustomModeWordsMatchPublishedValues) {
  EXPECT_EQ(encode_px4_custom_mode(px4_mode::offboard), 0x00060000U);
  EXPECT_EQ(encode_px4_custom_mode(px4_mode::posctl), 0x00030000U);
  EXPECT_EQ(encode_px4_custom_mode(px4_mode::auto_takeoff), 0x02040000U);
  EXPECT_EQ(encode_px4_custom_mode(px4_mode::auto_loiter), 0x03040000U);
  EXPECT_EQ(encode_px4_custom_mode(px4_mode::auto_rtl), 0x05040000U);
  EXPECT_EQ(encode_px4_custom_mode(px4_mode::auto_land), 0x06040000U);
  for (const std::uint32_t word : {0x00060000U, 0x02040000U, 0x0A040000U, 0x00070000U}) {
    EXPECT_EQ(encode_px4_custom_mode(decode_px4_custom_mode(word)), word);
  }
  EXPECT_EQ(decode_px4_custom_mode(0x0004FFFFU), Px4Mode::of(Px4MainMode::auto_mode));  // low bits ignored
}

TEST(MavlinkPx4Mode, DoSetModeCommandRoundTrips) {
  const CommandLong c = make_px4_set_mode(px4_mode::auto_land, true, 1, 1);
  EXPECT_EQ(c.command, MavCmd::do_set_mode);
  EXPECT_EQ(c.param1, 129.0F);
  EXPECT_EQ(c.param2, 4.0F);
  EXPECT_EQ(c.param3, 6.0F);
  EXPECT_EQ(px4_mode_from_command(c), px4_mode::auto_land);
  EXPECT_EQ(make_px4_set_mode(px4_mode::offboard, false, 1, 1).param1, 1.0F);
  CommandLong bad = c;
  bad.param1 = 128.0F;  // custom mode flag missing
  EXPECT_FALSE(px4_mode_from_command(bad).has_value());
  bad = c;
  bad.param2 = 4.5F;
  EXPECT_FALSE(px4_mode_from_command(bad).has_value());
  bad = c;
  bad.command = MavCmd::component_arm_disarm;
  EXPECT_FALSE(px4_mode_from_command(bad).has_value());
}

}  // namespace
}  // namespace vdt::mavlink
