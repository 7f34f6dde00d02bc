#pragma once

// A MAVLink frame as bytes on the wire, in a fixed-size buffer so that parsing and encoding never allocate.
// Header fields are read from the bytes, so a Frame can be forwarded verbatim (routers) or decoded.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "vdt/mavlink/codec.hpp"
#include "vdt/mavlink/definition.hpp"

namespace vdt::mavlink {

inline constexpr std::uint8_t kStxV1 = 0xFE;
inline constexpr std::uint8_t kStxV2 = 0xFD;
inline constexpr std::size_t kHeaderLenV1 = 6;
inline constexpr std::size_t kHeaderLenV2 = 10;
inline constexpr std::size_t kChecksumLen = 2;
inline constexpr std::size_t kSignatureBlockLen = 13;  // link_id, 6-byte timestamp, 6-byte signature
inline constexpr std::size_t kSignatureLen = 6;
inline constexpr std::size_t kMaxFrameLen = kHeaderLenV2 + kMaxPayloadLen + kChecksumLen + kSignatureBlockLen;
inline constexpr std::size_t kMinFrameLenV2 = kHeaderLenV2 + kChecksumLen;
inline constexpr std::uint8_t kIncompatSigned = 0x01;
inline constexpr std::uint8_t kIncompatKnownMask = kIncompatSigned;
static_assert(kMaxFrameLen == 280);

enum class Version : std::uint8_t { v1 = 1, v2 = 2 };

struct Frame {
  std::array<std::uint8_t, kMaxFrameLen> raw{};
  std::uint16_t size = 0;
  bool crc_checked = false;  // false: id not in the receiver's table, delivered unchecked for forwarding
  bool signature_checked = false;  // true: a SignatureVerifier accepted this frame's signature

  [[nodiscard]] Version version() const noexcept { return raw[0] == kStxV1 ? Version::v1 : Version::v2; }
  [[nodiscard]] bool is_v1() const noexcept { return raw[0] == kStxV1; }
  [[nodiscard]] std::size_t header_length() const noexcept { return is_v1() ? kHeaderLenV1 : kHeaderLenV2; }
  [[nodiscard]] std::uint8_t payload_length() const noexcept { return raw[1]; }
  [[nodiscard]] std::uint8_t incompat_flags() const noexcept { return is_v1() ? 0 : raw[2]; }
  [[nodiscard]] std::uint8_t compat_flags() const noexcept { return is_v1() ? 0 : raw[3]; }
  [[nodiscard]] std::uint8_t seq() const noexcept { return is_v1() ? raw[2] : raw[4]; }
  [[nodiscard]] std::uint8_t sysid() const noexcept { return is_v1() ? raw[3] : raw[5]; }
  [[nodiscard]] std::uint8_t compid() const noexcept { return is_v1() ? raw[4] : raw[6]; }
  [[nodiscard]] std::uint32_t msgid() const noexcept {
    return is_v1() ? raw[5]
                   : (std::uint32_t{raw[7]} | (std::uint32_t{raw[8]} << 8U) | (std::uint32_t{raw[9]} << 16U));
  }
  [[nodiscard]] bool is_signed() const noexcept { return !is_v1() && (raw[2] & kIncompatSigned) != 0; }
  [[nodiscard]] std::span<const std::uint8_t> payload() const noexcept {
    return {raw.data() + header_length(), payload_length()};
  }
  [[nodiscard]] std::uint16_t checksum() const noexcept {
    const std::size_t at = header_length() + payload_length();
    return static_cast<std::uint16_t>(raw[at] | (raw[at + 1] << 8U));
  }
  // Signature block accessors; meaningful only when is_signed().
  [[nodiscard]] std::size_t signature_block_offset() const noexcept {
    return kHeaderLenV2 + payload_length() + kChecksumLen;
  }
  [[nodiscard]] std::uint8_t link_id() const noexcept { return raw[signature_block_offset()]; }
  [[nodiscard]] std::uint64_t signing_timestamp() const noexcept {
    std::uint64_t ts = 0;
    for (std::size_t i = 0; i < 6; ++i) {
      ts |= std::uint64_t{raw[signature_block_offset() + 1 + i]} << (8U * i);
    }
    return ts;
  }
  [[nodiscard]] std::span<const std::uint8_t, kSignatureLen> signature() const noexcept {
    return std::span<const std::uint8_t, kSignatureLen>(raw.data() + signature_block_offset() + 7,
                                                        kSignatureLen);
  }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const noexcept { return {raw.data(), size}; }
};

// The typed message in `frame`, or nullopt when the frame carries another message id.
template <Message M>
std::optional<M> decode(const Frame& frame) noexcept {
  if (frame.msgid() != M::kId) {
    return std::nullopt;
  }
  return decode_payload<M>(frame.payload());
}

}  // namespace vdt::mavlink
