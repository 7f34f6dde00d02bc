#pragma once

// One MAVLink source (sysid, compid) on one link: owns the sequence number and, optionally, the signer.

#include <cstdint>
#include <optional>
#include <span>
#include <utility>

#include "vdt/mavlink/codec.hpp"
#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/serialize.hpp"
#include "vdt/mavlink/signing.hpp"

namespace vdt::mavlink {

class Sender {
 public:
  // Throws MavlinkError for sysid or compid 0 (broadcast addresses, invalid as a source).
  Sender(std::uint8_t sysid, std::uint8_t compid, std::optional<Signer> signer = std::nullopt);

  // Encodes into `out`, reusing its storage: the allocation-free path for a send loop.
  template <Message M>
  void encode(const M& msg, Frame& out) {
    std::array<std::uint8_t, kMaxPayloadLen> buf;  // NOLINT: every byte up to the returned length is written
    const std::size_t n = encode_payload(msg, buf);
    encode_raw(M::kId, kLayout<M>.crc_extra, std::span(buf.data(), n), out);
  }

  template <Message M>
  Frame encode(const M& msg) {
    Frame out;
    encode(msg, out);
    return out;
  }

  // A payload already in wire form (e.g. an unknown id being re-originated); takes the next sequence number.
  void encode_raw(std::uint32_t msgid, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                  Frame& out);

  [[nodiscard]] std::uint8_t sysid() const noexcept { return sysid_; }
  [[nodiscard]] std::uint8_t compid() const noexcept { return compid_; }
  [[nodiscard]] std::uint8_t next_sequence() const noexcept { return seq_; }
  [[nodiscard]] bool signing() const noexcept { return signer_.has_value(); }
  [[nodiscard]] const std::optional<Signer>& signer() const noexcept { return signer_; }
  // A new key (SETUP_SIGNING) or none; the sequence number runs on.
  void set_signer(std::optional<Signer> signer) { signer_ = std::move(signer); }

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
  std::optional<Signer> signer_;
};

}  // namespace vdt::mavlink
