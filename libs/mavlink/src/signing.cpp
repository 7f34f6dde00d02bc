#include "vdt/mavlink/signing.hpp"

#include <algorithm>
#include <chrono>
#include <string>

#include "vdt/mavlink/error.hpp"
#include "vdt/hash/sha256.hpp"

namespace vdt::mavlink {

using hash::Sha256;
using hash::sha256;
namespace {

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  return -1;
}

// Keeps the compiler from dropping the wipe of memory that is about to die.
void secure_zero(std::span<std::uint8_t> bytes) noexcept {
  volatile std::uint8_t* p = bytes.data();
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    p[i] = 0;
  }
}

}  // namespace

std::uint64_t system_unix_us() {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(now).count());
}

SigningKey::SigningKey(std::span<const std::uint8_t, kSize> bytes) noexcept {
  std::copy(bytes.begin(), bytes.end(), bytes_.begin());
}

SigningKey SigningKey::from_passphrase(std::string_view passphrase) noexcept {
  auto digest = sha256(passphrase);
  SigningKey key{std::span<const std::uint8_t, kSize>(digest)};
  secure_zero(digest);
  return key;
}

SigningKey SigningKey::from_hex(std::string_view hex) {
  if (hex.size() != 2 * kSize) {
    throw MavlinkError("signing key: expected " + std::to_string(2 * kSize) + " hex digits, got " +
                       std::to_string(hex.size()));
  }
  std::array<std::uint8_t, kSize> bytes{};
  for (std::size_t i = 0; i < kSize; ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) {
      secure_zero(bytes);
      throw MavlinkError("signing key: not a hex digit at position " +
                         std::to_string(2 * i + (hi < 0 ? 0 : 1)));
    }
    bytes[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  SigningKey key{std::span<const std::uint8_t, kSize>(bytes)};
  secure_zero(bytes);
  return key;
}

SigningKey::~SigningKey() {
  secure_zero(bytes_);
}

std::array<std::uint8_t, kSignatureLen> compute_signature(
    const SigningKey& key, std::span<const std::uint8_t> signed_part) noexcept {
  Sha256 h;
  h.update(key.bytes());
  h.update(signed_part);
  const auto digest = h.finish();
  std::array<std::uint8_t, kSignatureLen> out{};
  std::copy_n(digest.begin(), kSignatureLen, out.begin());
  return out;
}

bool signature_matches(const SigningKey& key, const Frame& frame) noexcept {
  if (!frame.is_signed() || frame.size < frame.signature_block_offset() + kSignatureBlockLen) {
    return false;
  }
  const auto expected =
      compute_signature(key, std::span(frame.raw.data(), frame.signature_block_offset() + 7));
  const auto got = frame.signature();
  std::uint8_t diff = 0;
  for (std::size_t i = 0; i < kSignatureLen; ++i) {
    diff = static_cast<std::uint8_t>(diff | (expected[i] ^ got[i]));
  }
  return diff == 0;
}

Signer::Signer(SigningKey key, std::uint8_t link_id, UnixClock clock, std::uint64_t last_timestamp)
    : key_(std::move(key)), link_id_(link_id), clock_(std::move(clock)), last_timestamp_(last_timestamp) {
  if (!clock_) {
    throw MavlinkError("Signer: no clock given");
  }
}

std::uint64_t Signer::next_timestamp() {
  const std::uint64_t now = signing_timestamp_from_unix_us(clock_());
  last_timestamp_ = std::max(now, last_timestamp_ + 1) & kSigningTimestampMask;
  return last_timestamp_;
}

void Signer::append_signature(Frame& frame) {
  const std::size_t at = frame.signature_block_offset();
  const std::uint64_t ts = next_timestamp();
  frame.raw[at] = link_id_;
  for (std::size_t i = 0; i < 6; ++i) {
    frame.raw[at + 1 + i] = static_cast<std::uint8_t>(ts >> (8U * i));
  }
  const auto sig = compute_signature(key_, std::span(frame.raw.data(), at + 7));
  std::copy(sig.begin(), sig.end(), frame.raw.begin() + static_cast<std::ptrdiff_t>(at + 7));
  frame.size = static_cast<std::uint16_t>(at + kSignatureBlockLen);
}

}  // namespace vdt::mavlink
