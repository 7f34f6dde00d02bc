// SHA-256 against FIPS 180 vectors; signing and verification: replay, stale streams, bad signatures,
// unsigned policy, stream table bound.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mavlink_test_util.hpp"
#include "vdt/mavlink/mavlink.hpp"

namespace vdt::mavlink {
namespace {

using hash::Sha256;
using hash::sha256;

using test::ManualClock;
using test::parse_all;

std::string hex(std::span<const std::uint8_t> bytes) { return hash::to_hex(bytes); }

TEST(MavlinkSigning, KeyFromPassphraseIsSha256AndHexIsValidated) {
  const SigningKey k = SigningKey::from_passphrase("abc");
  EXPECT_EQ(hex(k.bytes()), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(
      hex(SigningKey::from_hex("BA7816BF8F01CFEA414140DE5DAE2223B00361A396177A9CB410FF61F20015AD").bytes()),
      hex(k.bytes()));
  EXPECT_THROW(SigningKey::from_hex("abcd"), MavlinkError);
  try {
    SigningKey::from_hex(std::string(63, 'a') + "g");
    FAIL() << "no exception";
  } catch (const MavlinkError& e) {
    EXPECT_NE(std::string(e.what()).find("position 63"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("aaaa"), std::string::npos) << "key material echoed";
  }
}

TEST(MavlinkSigning, TimestampUnitsAndEpoch) {
  EXPECT_EQ(signing_timestamp_from_unix_us(1420070400ULL * 1000000ULL), 0U);
  EXPECT_EQ(signing_timestamp_from_unix_us(1420070401ULL * 1000000ULL), 100000U);
  EXPECT_EQ(signing_timestamp_from_unix_us(1420070400ULL * 1000000ULL + 25), 2U);
  EXPECT_EQ(unix_us_from_signing_timestamp(100000U), 1420070401ULL * 1000000ULL);
  EXPECT_EQ(signing_timestamp_from_unix_us(0), 0U);
}

TEST(MavlinkSigning, SignatureIsFirstSixBytesOfSha256OverKeyAndFrame) {
  ManualClock clock;
  const SigningKey key = SigningKey::from_passphrase("secret");
  Signer signer(key, 7, clock.clock());
  Heartbeat hb;
  hb.type = MavType::gcs;
  const Frame f = encode_frame(hb, FrameHeader{3, 255, 190, 0}, &signer);
  ASSERT_TRUE(f.is_signed());
  EXPECT_EQ(f.incompat_flags(), kIncompatSigned);
  EXPECT_EQ(f.size, kHeaderLenV2 + f.payload_length() + kChecksumLen + kSignatureBlockLen);
  EXPECT_EQ(f.link_id(), 7);
  EXPECT_EQ(f.signing_timestamp(), clock.ticks());
  Sha256 h;
  h.update(key.bytes());
  h.update(std::span(f.raw.data(), f.size - kSignatureLen));
  const auto digest = h.finish();
  EXPECT_TRUE(std::equal(f.signature().begin(), f.signature().end(), digest.begin()));
  EXPECT_TRUE(signature_matches(key, f));
  EXPECT_FALSE(signature_matches(SigningKey::from_passphrase("other"), f));
  // The signed flag is covered by the CRC: the unsigned frame of the same message has another checksum.
  EXPECT_NE(encode_frame(hb, FrameHeader{3, 255, 190, 0}).checksum(), f.checksum());
}

TEST(MavlinkSigning, SenderTimestampsStrictlyIncreaseFromMaxOfClockAndLast) {
  ManualClock clock;
  const std::uint64_t restored = clock.ticks() + 5000;  // persisted value ahead of the clock
  Sender sender(1, 1, Signer(SigningKey::from_passphrase("k"), 2, clock.clock(), restored));
  std::uint64_t last = restored;
  for (int i = 0; i < 10; ++i) {
    const Frame f = sender.encode(Attitude{});
    EXPECT_EQ(f.signing_timestamp(), last + 1);  // clock behind: last + 1, even within one tick
    last = f.signing_timestamp();
  }
  clock.advance_us(1'000'000);
  const Frame later = sender.encode(Attitude{});
  EXPECT_EQ(later.signing_timestamp(), clock.ticks());  // clock ahead again: the clock wins
  EXPECT_EQ(sender.signer()->last_timestamp(), clock.ticks());
}

struct SignedLink {
  ManualClock clock;
  SigningKey key = SigningKey::from_passphrase("kp2-link");
  Sender sender{1, 1, Signer(key, 0, clock.clock())};
  StreamParser receiver{ParserConfig{}, SignatureVerifier(key, SigningPolicy{}, clock.clock())};
};

TEST(MavlinkSigning, SignedFramesVerifyAndReplayIsRejected) {
  SignedLink link;
  const Frame a = link.sender.encode(Attitude{});
  const Frame b = link.sender.encode(Attitude{});
  auto got = parse_all(link.receiver, a.bytes());
  ASSERT_EQ(got.size(), 1U);
  EXPECT_TRUE(got[0].signature_checked);
  EXPECT_EQ(parse_all(link.receiver, b.bytes()).size(), 1U);
  EXPECT_TRUE(parse_all(link.receiver, a.bytes()).empty());  // older
  EXPECT_TRUE(parse_all(link.receiver, b.bytes()).empty());  // equal
  EXPECT_EQ(link.receiver.stats().replay, 2U);
  EXPECT_EQ(link.receiver.stats().frames, 2U);
  EXPECT_EQ(link.receiver.verifier()->last_timestamp(1, 1, 0), b.signing_timestamp());
}

TEST(MavlinkSigning, StreamsAreKeyedBySysidCompidAndLinkId) {
  SignedLink link;
  Sender other_link(1, 1, Signer(link.key, 1, link.clock.clock()));
  Sender other_comp(1, 2, Signer(link.key, 0, link.clock.clock()));
  const Frame a = link.sender.encode(Attitude{});
  const Frame b = other_link.encode(Attitude{});
  const Frame c = other_comp.encode(Attitude{});
  ASSERT_EQ(a.signing_timestamp(), b.signing_timestamp());
  EXPECT_EQ(parse_all(link.receiver, a.bytes()).size(), 1U);
  EXPECT_EQ(parse_all(link.receiver, b.bytes()).size(), 1U);
  EXPECT_EQ(parse_all(link.receiver, c.bytes()).size(), 1U);
  EXPECT_EQ(link.receiver.verifier()->stream_count(), 3U);
}

TEST(MavlinkSigning, NewStreamMoreThan60SecondsOldIsRejected) {
  ManualClock sender_clock;
  ManualClock receiver_clock;
  const SigningKey key = SigningKey::from_passphrase("k");
  StreamParser receiver(ParserConfig{}, SignatureVerifier(key, SigningPolicy{}, receiver_clock.clock()));
  *sender_clock.now = *receiver_clock.now - 61'000'000;
  Sender stale(1, 1, Signer(key, 0, sender_clock.clock()));
  EXPECT_TRUE(parse_all(receiver, stale.encode(Heartbeat{}).bytes()).empty());
  EXPECT_EQ(receiver.stats().stale_stream, 1U);
  EXPECT_EQ(receiver.verifier()->stream_count(), 0U);

  *sender_clock.now = *receiver_clock.now - 59'000'000;
  EXPECT_EQ(parse_all(receiver, stale.encode(Heartbeat{}).bytes()).size(), 1U);  // within 60 s: accepted
  // Once known, the stream may continue from its own (older) timeline.
  EXPECT_EQ(parse_all(receiver, stale.encode(Heartbeat{}).bytes()).size(), 1U);
}

TEST(MavlinkSigning, BadSignatureIsRejectedAndDoesNotUpdateState) {
  SignedLink link;
  link.clock.advance_us(10'000'000);
  Frame forged = link.sender.encode(Attitude{});
  *link.clock.now -= 9'999'999;  // the genuine next frame is older than the forged one
  forged.raw[forged.size - 1] ^= 0x5A;
  EXPECT_TRUE(parse_all(link.receiver, forged.bytes()).empty());
  EXPECT_EQ(link.receiver.stats().bad_signature, 1U);
  EXPECT_EQ(link.receiver.verifier()->stream_count(), 0U);
  EXPECT_EQ(link.receiver.verifier()->own_timestamp(), link.clock.ticks());

  // Wrong key, intact frame.
  Sender wrong_key(1, 1, Signer(SigningKey::from_passphrase("not-it"), 0, link.clock.clock()));
  EXPECT_TRUE(parse_all(link.receiver, wrong_key.encode(Attitude{}).bytes()).empty());
  EXPECT_EQ(link.receiver.stats().bad_signature, 2U);

  // The genuine sender is not locked out by the forged (newer) timestamp.
  Sender genuine(1, 1, Signer(link.key, 0, link.clock.clock()));
  EXPECT_EQ(parse_all(link.receiver, genuine.encode(Attitude{}).bytes()).size(), 1U);
}

TEST(MavlinkSigning, UnsignedRejectedWhenRequiredExceptAllowList) {
  SignedLink link;
  Sender plain(1, 1);
  EXPECT_TRUE(parse_all(link.receiver, plain.encode(Heartbeat{}).bytes()).empty());
  EXPECT_TRUE(
      parse_all(link.receiver, encode_frame_v1(Heartbeat{}, FrameHeader{0, 1, 1, 0}).bytes()).empty());
  EXPECT_EQ(link.receiver.stats().unsigned_rejected, 2U);

  Frame radio;
  const std::array<std::uint8_t, 9> payload{1, 2, 3, 4, 5, 6, 7, 8, 9};
  plain.encode_raw(msgid::radio_status, 185, payload, radio);
  const auto got = parse_all(link.receiver, radio.bytes());
  ASSERT_EQ(got.size(), 1U);
  EXPECT_FALSE(got[0].signature_checked);

  SigningPolicy lax;
  lax.require_signed = false;
  StreamParser optional_signing(ParserConfig{}, SignatureVerifier(link.key, lax, link.clock.clock()));
  EXPECT_EQ(parse_all(optional_signing, plain.encode(Heartbeat{}).bytes()).size(), 1U);
  // Signed frames are still verified when signing is optional.
  Frame bad = link.sender.encode(Heartbeat{});
  bad.raw[bad.size - 2] ^= 1;
  EXPECT_TRUE(parse_all(optional_signing, bad.bytes()).empty());
  EXPECT_EQ(optional_signing.stats().bad_signature, 1U);

  SigningPolicy no_allow_list;
  no_allow_list.unsigned_allowed.clear();
  StreamParser strict(ParserConfig{}, SignatureVerifier(link.key, no_allow_list, link.clock.clock()));
  EXPECT_TRUE(parse_all(strict, radio.bytes()).empty());
  EXPECT_EQ(strict.stats().unsigned_rejected, 1U);
}

TEST(MavlinkSigning, StreamTableIsBoundedAt16) {
  SignedLink link;
  for (std::uint8_t link_id = 0; link_id < 20; ++link_id) {
    Sender s(1, 1, Signer(link.key, link_id, link.clock.clock()));
    parse_all(link.receiver, s.encode(Heartbeat{}).bytes());
  }
  EXPECT_EQ(link.receiver.verifier()->stream_count(), kMaxSigningStreams);
  EXPECT_EQ(link.receiver.stats().frames, 16U);
  EXPECT_EQ(link.receiver.stats().stream_table_full, 4U);
}

}  // namespace
}  // namespace vdt::mavlink

namespace vdt::mavlink {
namespace {

TEST(MavlinkSigning, LogCopyDropsTheSignatureAndStaysValid) {
  test::ManualClock clock;
  std::mt19937_64 rng(5);
  const auto sp = test::random_message<SetPositionTargetLocalNed>(rng);
  Signer signer(SigningKey::from_passphrase("k"), 1, clock.clock());
  const Frame signed_frame = encode_frame(sp, FrameHeader{4, 1, 1, 0}, &signer);
  const auto stripped = without_signature(signed_frame);
  ASSERT_TRUE(stripped.has_value());
  EXPECT_FALSE(stripped->is_signed());
  EXPECT_EQ(stripped->size, signed_frame.size - kSignatureBlockLen);
  // Identical to the frame an unsigned sender would have produced, so any tool can read the log.
  const Frame unsigned_frame = encode_frame(sp, FrameHeader{4, 1, 1, 0});
  EXPECT_TRUE(std::ranges::equal(stripped->bytes(), unsigned_frame.bytes()));

  Frame unknown;
  Sender s(1, 1, Signer(SigningKey::from_passphrase("k"), 1, clock.clock()));
  s.encode_raw(60000, 0, std::array<std::uint8_t, 2>{1, 2}, unknown);
  EXPECT_FALSE(without_signature(unknown).has_value());
  EXPECT_TRUE(without_signature(unsigned_frame).has_value());
}

}  // namespace
}  // namespace vdt::mavlink
