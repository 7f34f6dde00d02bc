// Stream parser: several frames per datagram, split input, resync after garbage, each error kind counted.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mavlink_test_util.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink {
namespace {

using test::append;
using test::parse_all;

std::vector<Frame> some_frames(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Sender sender(1, 1);
  std::vector<Frame> out;
  for (std::size_t i = 0; i < count; ++i) {
    switch (i % 4) {
      case 0:
        out.push_back(sender.encode(test::random_message<SetPositionTargetLocalNed>(rng)));
        break;
      case 1:
        out.push_back(sender.encode(test::random_message<Attitude>(rng)));
        break;
      case 2:
        out.push_back(sender.encode(test::random_message<Odometry>(rng)));
        break;
      default:
        out.push_back(sender.encode(test::random_message<Heartbeat>(rng)));
        break;
    }
  }
  return out;
}

void expect_same_frames(const std::vector<Frame>& got, const std::vector<Frame>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_TRUE(std::ranges::equal(got[i].bytes(), want[i].bytes())) << "frame " << i;
  }
}

void expect_balanced(const StreamParser& p) {
  const ParserStats& s = p.stats();
  EXPECT_EQ(s.bytes_in, s.bytes_delivered + s.bytes_discarded + p.pending());
}

std::vector<std::uint8_t> with_fixed_crc(std::vector<std::uint8_t> raw, std::uint8_t crc_extra) {
  const std::size_t len = raw[1];
  std::uint16_t crc = crc_x25(std::span<const std::uint8_t>(raw.data() + 1, kHeaderLenV2 - 1 + len));
  crc = crc_accumulate(crc_extra, crc);
  raw[kHeaderLenV2 + len] = static_cast<std::uint8_t>(crc);
  raw[kHeaderLenV2 + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  return raw;
}

std::vector<std::uint8_t> bytes_of(const Frame& f) {
  return {f.bytes().begin(), f.bytes().end()};
}

TEST(MavlinkParser, OneDatagramWithSeveralFrames) {
  const auto frames = some_frames(12, 1);
  std::vector<std::uint8_t> datagram;
  for (const auto& f : frames) {
    append(datagram, f);
  }
  StreamParser parser;
  expect_same_frames(parse_all(parser, datagram), frames);
  EXPECT_EQ(parser.stats().frames, frames.size());
  EXPECT_EQ(parser.stats().errors(), 0U);
  expect_balanced(parser);
}

TEST(MavlinkParser, ByteStreamSplitAnywhereGivesTheSameFrames) {
  const auto frames = some_frames(40, 2);
  std::vector<std::uint8_t> stream;
  for (const auto& f : frames) {
    append(stream, f);
  }
  std::mt19937_64 rng(3);
  StreamParser parser;
  std::vector<Frame> got;
  std::size_t pos = 0;
  while (pos < stream.size()) {
    const std::size_t n =
        std::min<std::size_t>(stream.size() - pos, std::uniform_int_distribution<std::size_t>(1, 700)(rng));
    parser.feed(std::span(stream.data() + pos, n), test::FrameCollector{&got});
    pos += n;
  }
  parser.flush(test::FrameCollector{&got});
  expect_same_frames(got, frames);
  EXPECT_EQ(parser.stats().errors(), 0U);
  expect_balanced(parser);
}

TEST(MavlinkParser, ResyncsAfterGarbageIncludingFalseStartBytes) {
  const auto frames = some_frames(6, 4);
  std::vector<std::uint8_t> stream{0x00, 0x13, kStxV2, 0x55, kStxV1, 0x02, 0xAA};
  append(stream, frames[0]);
  // A false STX whose length byte swallows the next real frame: found again by rescanning.
  stream.push_back(kStxV2);
  stream.push_back(200);
  stream.push_back(0);
  append(stream, frames[1]);
  append(stream, frames[2]);
  stream.insert(stream.end(), {kStxV2, kStxV2, kStxV2});
  append(stream, frames[3]);
  // A corrupted frame followed directly by a good one.
  auto broken = bytes_of(frames[4]);
  broken[kHeaderLenV2 + 2] ^= 0x40;
  stream.insert(stream.end(), broken.begin(), broken.end());
  append(stream, frames[5]);

  StreamParser parser;
  const auto got = parse_all(parser, stream);
  expect_same_frames(got, {frames[0], frames[1], frames[2], frames[3], frames[5]});
  EXPECT_GE(parser.stats().bad_crc, 1U);
  EXPECT_GT(parser.stats().bytes_discarded, 0U);
  EXPECT_EQ(parser.pending(), 0U);
  expect_balanced(parser);
}

TEST(MavlinkParser, BadCrcCounted) {
  auto raw = bytes_of(some_frames(1, 5)[0]);
  raw[raw.size() - 1] ^= 0x01;
  StreamParser parser;
  EXPECT_TRUE(parse_all(parser, raw).empty());
  EXPECT_EQ(parser.stats().bad_crc, 1U);
}

TEST(MavlinkParser, UnknownIdDeliveredUncheckedForRoutersAndDroppedWhenStrict) {
  Sender sender(5, 6);
  Frame f;
  const std::array<std::uint8_t, 4> payload{1, 2, 3, 4};
  sender.encode_raw(109, 185, payload, f);  // RADIO_STATUS: not in our typed set
  {
    StreamParser router;
    const auto got = parse_all(router, f.bytes());
    ASSERT_EQ(got.size(), 1U);
    EXPECT_FALSE(got[0].crc_checked);
    EXPECT_EQ(got[0].msgid(), 109U);
    EXPECT_EQ(router.stats().unknown_id, 1U);
    EXPECT_EQ(router.stats().frames, 1U);
  }
  {
    StreamParser strict(ParserConfig{.deliver_unknown = false});
    EXPECT_TRUE(parse_all(strict, f.bytes()).empty());
    EXPECT_EQ(strict.stats().unknown_id, 1U);
    EXPECT_EQ(strict.stats().frames, 0U);
  }
}

TEST(MavlinkParser, TruncatedFrameAtEndOfDatagramCounted) {
  const auto frames = some_frames(2, 6);
  std::vector<std::uint8_t> datagram = bytes_of(frames[0]);
  const auto second = bytes_of(frames[1]);
  datagram.insert(datagram.end(), second.begin(), second.begin() + 20);
  StreamParser parser;
  const auto got = parse_all(parser, datagram);
  expect_same_frames(got, {frames[0]});
  EXPECT_GE(parser.stats().truncated, 1U);
  EXPECT_EQ(parser.pending(), 0U);
  expect_balanced(parser);

  // Stream semantics: the same partial frame waits for its remainder instead.
  StreamParser stream;
  std::vector<Frame> out;
  stream.feed(datagram, test::FrameCollector{&out});
  EXPECT_EQ(stream.stats().truncated, 0U);
  stream.feed(std::span(second).subspan(20), test::FrameCollector{&out});
  expect_same_frames(out, frames);
}

TEST(MavlinkParser, UnknownIncompatFlagsDropTheFrame) {
  auto raw = bytes_of(some_frames(1, 7)[0]);
  raw[2] = 0x02;
  raw = with_fixed_crc(raw, kLayout<SetPositionTargetLocalNed>.crc_extra);  // even a valid CRC does not help
  StreamParser parser;
  EXPECT_TRUE(parse_all(parser, raw).empty());
  EXPECT_EQ(parser.stats().bad_incompat_flags, 1U);
  EXPECT_EQ(parser.stats().frames, 0U);
}

TEST(MavlinkParser, PayloadLongerThanTheMessageIsBadLength) {
  std::vector<std::uint8_t> payload(kLayout<Heartbeat>.max_length + 1, 7);
  Frame f;
  serialize_v2(FrameHeader{0, 1, 1, 0}, Heartbeat::kId, kLayout<Heartbeat>.crc_extra, payload, nullptr, f);
  StreamParser parser;
  EXPECT_TRUE(parse_all(parser, f.bytes()).empty());
  EXPECT_EQ(parser.stats().bad_length, 1U);

  // MAVLink 1 has no truncation: shorter than the base length is bad too.
  Frame v1;
  serialize_v1(FrameHeader{0, 1, 1, 0}, Heartbeat::kId, kLayout<Heartbeat>.crc_extra,
               std::span(payload.data(), 5), v1);
  StreamParser parser1;
  EXPECT_TRUE(parse_all(parser1, v1.bytes()).empty());
  EXPECT_EQ(parser1.stats().bad_length, 1U);
}

TEST(MavlinkParser, ZeroSourceRejectedByStrictReceiver) {
  const Frame from_sys0 = encode_frame(Heartbeat{}, FrameHeader{0, 0, 1, 0});
  const Frame from_comp0 = encode_frame(Heartbeat{}, FrameHeader{0, 1, 0, 0});
  StreamParser strict;
  EXPECT_TRUE(parse_all(strict, from_sys0.bytes()).empty());
  EXPECT_TRUE(parse_all(strict, from_comp0.bytes()).empty());
  EXPECT_EQ(strict.stats().invalid_source, 2U);
  StreamParser lenient(ParserConfig{.reject_zero_source = false});
  EXPECT_EQ(parse_all(lenient, from_sys0.bytes()).size(), 1U);
}

TEST(MavlinkParser, V1CanBeTurnedOff) {
  const Frame v1 = encode_frame_v1(Heartbeat{}, FrameHeader{0, 1, 1, 0});
  StreamParser parser(ParserConfig{.accept_v1 = false});
  EXPECT_TRUE(parse_all(parser, v1.bytes()).empty());
  EXPECT_EQ(parser.stats().v1_rejected, 1U);
}

TEST(MavlinkParser, SignedFramesPassWithoutVerifierButUnchecked) {
  test::ManualClock clock;
  Sender sender(1, 1, Signer(SigningKey::from_passphrase("k"), 0, clock.clock()));
  const Frame f = sender.encode(Attitude{});
  StreamParser parser;
  const auto got = parse_all(parser, f.bytes());
  ASSERT_EQ(got.size(), 1U);
  EXPECT_TRUE(got[0].is_signed());
  EXPECT_FALSE(got[0].signature_checked);
  EXPECT_EQ(parser.stats().frames_signed, 1U);
}

}  // namespace
}  // namespace vdt::mavlink
