// Deterministic fuzz run in the regular suite: 200k seeded inputs - random bytes, valid frame sequences and
// mutations of them - through the same invariant checks as the libFuzzer target. Also checks that the
// corpus reaches every error kind, so the invariants are exercised on every rejection path.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mavlink_parser_check.hpp"
#include "mavlink_test_util.hpp"

namespace vdt::mavlink::fuzz {
namespace {

class CorpusGenerator {
 public:
  explicit CorpusGenerator(std::uint64_t seed) : rng_(seed) { build_pool(); }

  std::vector<std::uint8_t> next() {
    std::vector<std::uint8_t> input{static_cast<std::uint8_t>(rng_())};
    switch (pick(10)) {
      case 0:
        random_bytes(input, pick(600));
        break;
      case 1:
      case 2:
        frames(input, 1 + pick(5));
        break;
      default:
        frames(input, 1 + pick(5));
        mutate(input);
        break;
    }
    return input;
  }

 private:
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  void random_bytes(std::vector<std::uint8_t>& out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      // Start bytes are over-represented so that random data keeps opening candidate frames.
      out.push_back(pick(8) == 0 ? (pick(2) == 0 ? kStxV2 : kStxV1) : static_cast<std::uint8_t>(rng_()));
    }
  }

  template <Message M>
  void add_message_frames() {
    test::ManualClock near;
    *near.now = kFuzzClockUnixUs - 5'000'000;
    test::ManualClock old;
    *old.now = kFuzzClockUnixUs - 120'000'000;
    for (int i = 0; i < 6; ++i) {
      const M msg = test::random_message<M>(rng_);
      const auto sys = static_cast<std::uint8_t>(pick(4));  // 0 sometimes: invalid source
      const auto comp = static_cast<std::uint8_t>(1 + pick(3));
      const FrameHeader header{static_cast<std::uint8_t>(rng_()), sys, comp, 0};
      pool_.push_back(encode_frame(msg, header));
      if (M::kId <= 255) {
        pool_.push_back(encode_frame_v1(msg, header));
      }
      Signer good(fuzz_key(), static_cast<std::uint8_t>(pick(3)), near.clock());
      near.advance_us(1000);
      pool_.push_back(encode_frame(msg, header, &good));
      Signer stale(fuzz_key(), 9, old.clock());
      pool_.push_back(encode_frame(msg, header, &stale));
      Signer wrong(SigningKey::from_passphrase("wrong"), 0, near.clock());
      pool_.push_back(encode_frame(msg, header, &wrong));
    }
  }

  void build_pool() {
    for_each_message(CommonMessages{}, [&](auto tag) { add_message_frames<decltype(tag)>(); });
    // Well-formed frames of known ids with impossible lengths: a CRC-valid frame from a buggy sender.
    for (int i = 0; i < 10; ++i) {
      std::vector<std::uint8_t> payload(kLayout<Heartbeat>.max_length + 1 + pick(40), 0x11);
      Frame f;
      serialize_v2(FrameHeader{0, 1, 1, 0}, Heartbeat::kId, kLayout<Heartbeat>.crc_extra, payload, nullptr,
                   f);
      pool_.push_back(f);
      serialize_v1(FrameHeader{0, 1, 1, 0}, Attitude::kId, kLayout<Attitude>.crc_extra,
                   std::span(payload.data(), pick(kLayout<Attitude>.base_length)), f);
      pool_.push_back(f);
    }
    Sender router_traffic(7, 7);
    for (int i = 0; i < 20; ++i) {
      std::vector<std::uint8_t> payload(pick(60));
      for (auto& b : payload) {
        b = static_cast<std::uint8_t>(rng_());
      }
      Frame f;
      const std::uint32_t id =
          i % 2 == 0 ? msgid::radio_status : 1000 + static_cast<std::uint32_t>(pick(5000));
      router_traffic.encode_raw(id, 0, payload, f);
      pool_.push_back(f);
    }
  }

  void frames(std::vector<std::uint8_t>& out, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const Frame& f = pool_[pick(pool_.size())];
      out.insert(out.end(), f.bytes().begin(), f.bytes().end());
      if (pick(6) == 0) {  // replay of the same frame
        out.insert(out.end(), f.bytes().begin(), f.bytes().end());
      }
      if (pick(5) == 0) {
        random_bytes(out, pick(12));
      }
    }
  }

  void mutate(std::vector<std::uint8_t>& in) {
    const std::size_t n_mut = 1 + pick(4);
    for (std::size_t k = 0; k < n_mut && in.size() > 1; ++k) {
      const std::size_t at = 1 + pick(in.size() - 1);
      switch (pick(7)) {
        case 0:
          in[at] ^= static_cast<std::uint8_t>(1U << pick(8));
          break;
        case 1:
          in[at] = static_cast<std::uint8_t>(rng_());
          break;
        case 2:
          in[at] = pick(2) == 0 ? kStxV2 : kStxV1;
          break;
        case 3:
          in.erase(in.begin() + static_cast<std::ptrdiff_t>(at));
          break;
        case 4:
          in.insert(in.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::uint8_t>(rng_()));
          break;
        case 5:
          in.resize(at);  // cut off: truncated frame at the end of the datagram
          break;
        default:
          // Flip a header field of a frame that starts here, if one does: length, incompat flags.
          if (in[at] == kStxV2 && at + 2 < in.size()) {
            in[at + 1 + pick(2)] = static_cast<std::uint8_t>(rng_());
          }
          break;
      }
    }
  }

  std::mt19937_64 rng_;
  std::vector<Frame> pool_;
};

TEST(MavlinkFuzzCorpus, TwoHundredThousandInputsKeepTheInvariants) {
  CorpusGenerator gen(0x5EED'2024);
  ParserStats totals;
  std::size_t failures = 0;
  for (int i = 0; i < 200'000; ++i) {
    const auto input = gen.next();
    if (const auto problem = check_parser_input(input, &totals)) {
      if (++failures <= 5) {
        ADD_FAILURE() << "input " << i << ": " << *problem;
      }
    }
  }
  EXPECT_EQ(failures, 0U);
  // The corpus must reach every path, or the invariants above were not tested there.
  EXPECT_GT(totals.frames, 100'000U);
  EXPECT_GT(totals.frames_v1, 0U);
  EXPECT_GT(totals.frames_signed, 0U);
  EXPECT_GT(totals.unknown_id, 0U);
  EXPECT_GT(totals.bad_crc, 0U);
  EXPECT_GT(totals.bad_signature, 0U);
  EXPECT_GT(totals.replay, 0U);
  EXPECT_GT(totals.stale_stream, 0U);
  EXPECT_GT(totals.unsigned_rejected, 0U);
  EXPECT_GT(totals.truncated, 0U);
  EXPECT_GT(totals.bad_incompat_flags, 0U);
  EXPECT_GT(totals.bad_length, 0U);
  EXPECT_GT(totals.invalid_source, 0U);
  EXPECT_GT(totals.v1_rejected, 0U);
  std::cout << "corpus totals: " << to_string(totals) << "\n";
}

}  // namespace
}  // namespace vdt::mavlink::fuzz
