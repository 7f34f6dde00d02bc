#pragma once

// MAVLink 2 message signing, sender side, and the pieces shared with the verifier.
// Keys never leave SigningKey except through bytes(); nothing here formats a key, so a key cannot end up in
// a log by accident. SigningKey wipes its bytes when destroyed.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>

#include "vdt/mavlink/frame.hpp"

namespace vdt::mavlink {

// Signing timestamps count 10 microseconds since 2015-01-01T00:00:00Z, in 48 bits.
inline constexpr std::uint64_t kSigningEpochUnixSeconds = 1420070400ULL;
inline constexpr std::uint64_t kSigningEpochUnixUs = kSigningEpochUnixSeconds * 1000000ULL;
inline constexpr std::uint64_t kSigningTimestampMask = (std::uint64_t{1} << 48U) - 1U;
inline constexpr std::uint64_t kSigningTicksPerSecond = 100000ULL;

constexpr std::uint64_t signing_timestamp_from_unix_us(std::uint64_t unix_us) noexcept {
  return unix_us <= kSigningEpochUnixUs ? 0 : ((unix_us - kSigningEpochUnixUs) / 10U) & kSigningTimestampMask;
}
constexpr std::uint64_t unix_us_from_signing_timestamp(std::uint64_t ts) noexcept {
  return kSigningEpochUnixUs + ts * 10U;
}

// Microseconds since the Unix epoch. Injected so that tests and simulations control signing time.
using UnixClock = std::function<std::uint64_t()>;
std::uint64_t system_unix_us();

class SigningKey {
 public:
  static constexpr std::size_t kSize = 32;

  explicit SigningKey(std::span<const std::uint8_t, kSize> bytes) noexcept;
  // What ground tools (Mission Planner, QGC, node-mavlink) do: key = SHA-256(passphrase).
  static SigningKey from_passphrase(std::string_view passphrase) noexcept;
  // 64 hex digits; throws MavlinkError naming the position of a bad digit (never echoing the key).
  static SigningKey from_hex(std::string_view hex);

  SigningKey(const SigningKey&) = default;
  SigningKey& operator=(const SigningKey&) = default;
  ~SigningKey();

  [[nodiscard]] std::span<const std::uint8_t, kSize> bytes() const noexcept { return bytes_; }

 private:
  std::array<std::uint8_t, kSize> bytes_{};
};

// First 6 bytes of SHA-256(key || frame from STX up to and including the 6 timestamp bytes).
std::array<std::uint8_t, kSignatureLen> compute_signature(const SigningKey& key,
                                                          std::span<const std::uint8_t> signed_part) noexcept;

// Recomputes the signature of a signed v2 frame and compares in constant time.
bool signature_matches(const SigningKey& key, const Frame& frame) noexcept;

// Signs outgoing frames of one link. Timestamps strictly increase: each is max(clock, last + 1), so a clock
// that steps back, or a burst within one 10 us tick, never repeats a timestamp on the (sysid, compid,
// link_id) streams this signer serves. Persist last_timestamp() across restarts and pass it back in to keep
// that true.
class Signer {
 public:
  Signer(SigningKey key, std::uint8_t link_id, UnixClock clock = system_unix_us,
         std::uint64_t last_timestamp = 0);

  // Appends link id, timestamp and signature to a v2 frame whose incompat flags already have the signed bit
  // and whose CRC is written (the CRC covers the flag).
  void append_signature(Frame& frame);

  [[nodiscard]] std::uint8_t link_id() const noexcept { return link_id_; }
  [[nodiscard]] std::uint64_t last_timestamp() const noexcept { return last_timestamp_; }

 private:
  std::uint64_t next_timestamp();

  SigningKey key_;
  std::uint8_t link_id_;
  UnixClock clock_;
  std::uint64_t last_timestamp_;
};

}  // namespace vdt::mavlink
