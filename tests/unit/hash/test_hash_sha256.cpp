#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vdt/hash/sha256.hpp"

namespace vdt::hash {
namespace {

// FIPS 180-2 appendix B test vectors.
TEST(Sha256, MatchesTheStandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, ChunkedUpdatesEqualOneShot) {
  std::vector<std::uint8_t> message(200);
  for (std::size_t i = 0; i < message.size(); ++i) message[i] = static_cast<std::uint8_t>(i * 37 + 11);
  const std::string whole = sha256_hex(message);
  for (std::size_t split = 0; split <= message.size(); ++split) {
    Sha256 h;
    h.update(std::span(message.data(), split));
    h.update(std::span(message.data() + split, message.size() - split));
    const auto digest = h.finish();
    EXPECT_EQ(to_hex(digest), whole) << "split at " << split;
  }
}

TEST(Sha256, OneBitChangesTheDigest) {
  EXPECT_NE(sha256_hex("0.3546"), sha256_hex("0.3547"));
}

}  // namespace
}  // namespace vdt::hash
