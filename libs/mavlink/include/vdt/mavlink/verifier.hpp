#pragma once

// Receiver side of MAVLink 2 signing: signature check, per-stream replay protection, unsigned policy.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "vdt/mavlink/enums.hpp"
#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/signing.hpp"

namespace vdt::mavlink {

// Bound of the stream table, as in the reference C library.
inline constexpr std::size_t kMaxSigningStreams = 16;
// A stream not seen before is accepted only if its timestamp is at most this much older than ours.
inline constexpr std::uint64_t kNewStreamMaxAgeTicks = 60U * kSigningTicksPerSecond;

struct SigningPolicy {
  // Reject unsigned (and MAVLink 1) frames, except ids on the allow-list.
  bool require_signed = true;
  // PX4's always-unsigned set: messages radios and ADS-B receivers inject without a key.
  std::vector<std::uint32_t> unsigned_allowed{msgid::radio_status, msgid::adsb_vehicle, msgid::collision};
};

enum class SignatureCheck : std::uint8_t {
  accepted,           // signed, valid, newer than the stream's last timestamp
  unsigned_accepted,  // unsigned, and signing is not required
  unsigned_allowed,   // unsigned, signing required, id on the allow-list
  bad_signature,
  replay,             // timestamp <= the stream's last timestamp
  stale_stream,       // new stream whose timestamp is more than 60 s older than ours
  stream_table_full,  // new stream but the table already holds kMaxSigningStreams streams
  unsigned_rejected,
};

constexpr bool is_accepted(SignatureCheck c) noexcept {
  return c == SignatureCheck::accepted || c == SignatureCheck::unsigned_accepted ||
         c == SignatureCheck::unsigned_allowed;
}

class SignatureVerifier {
 public:
  explicit SignatureVerifier(SigningKey key, SigningPolicy policy = {}, UnixClock clock = system_unix_us);

  // Checks one received frame. State (stream table, own timestamp) changes only for an accepted signed frame,
  // so a forged or corrupted frame cannot advance a stream and lock out the genuine sender.
  SignatureCheck check(const Frame& frame);

  // max(clock, newest accepted timestamp): the reference a new stream's age is measured against.
  [[nodiscard]] std::uint64_t own_timestamp() const;
  [[nodiscard]] std::size_t stream_count() const noexcept { return stream_count_; }
  [[nodiscard]] std::optional<std::uint64_t> last_timestamp(std::uint8_t sysid, std::uint8_t compid,
                                                            std::uint8_t link_id) const noexcept;
  [[nodiscard]] const SigningPolicy& policy() const noexcept { return policy_; }

 private:
  struct Stream {
    std::uint8_t sysid = 0;
    std::uint8_t compid = 0;
    std::uint8_t link_id = 0;
    std::uint64_t last_timestamp = 0;
  };

  SigningKey key_;
  SigningPolicy policy_;
  UnixClock clock_;
  std::array<Stream, kMaxSigningStreams> streams_{};
  std::size_t stream_count_ = 0;
  std::uint64_t newest_accepted_ = 0;
};

}  // namespace vdt::mavlink
