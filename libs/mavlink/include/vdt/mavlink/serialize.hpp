#pragma once

// Frame serialization. MAVLink 2 frames carry the truncated payload; MAVLink 1 frames the base fields only.

#include <cstddef>
#include <cstdint>
#include <span>

#include "vdt/mavlink/codec.hpp"
#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/signing.hpp"

namespace vdt::mavlink {

struct FrameHeader {
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint8_t compat_flags = 0;
};

// Length after MAVLink 2 truncation: trailing zero bytes removed, but never the first byte, so an all-zero
// payload keeps length 1 (and an empty one stays 0).
constexpr std::size_t truncated_length(std::span<const std::uint8_t> payload) noexcept {
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) {
    --n;
  }
  return n;
}

// Writes a v2 frame into `out`. `payload` is the full payload; it is truncated here. With a signer the frame
// is signed (signed bit set before the CRC, signature block appended). Throws MavlinkError if the payload
// exceeds 255 bytes or the message id 24 bits.
void serialize_v2(const FrameHeader& header, std::uint32_t msgid, std::uint8_t crc_extra,
                  std::span<const std::uint8_t> payload, Signer* signer, Frame& out);

// Writes a v1 frame (no truncation). Throws MavlinkError if msgid > 255 or the payload exceeds 255 bytes.
void serialize_v1(const FrameHeader& header, std::uint32_t msgid, std::uint8_t crc_extra,
                  std::span<const std::uint8_t> payload, Frame& out);

template <Message M>
void encode_frame(const M& msg, const FrameHeader& header, Signer* signer, Frame& out) {
  std::array<std::uint8_t, kMaxPayloadLen> buf;  // NOLINT: every byte up to the returned length is written
  const std::size_t n = encode_payload(msg, buf);
  serialize_v2(header, M::kId, kLayout<M>.crc_extra, std::span(buf.data(), n), signer, out);
}

template <Message M>
Frame encode_frame(const M& msg, const FrameHeader& header, Signer* signer = nullptr) {
  Frame out;
  encode_frame(msg, header, signer, out);
  return out;
}

// MAVLink 1 carries no extension fields: only the base length goes on the wire.
template <Message M>
Frame encode_frame_v1(const M& msg, const FrameHeader& header) {
  std::array<std::uint8_t, kMaxPayloadLen> buf;  // NOLINT: see encode_frame
  encode_payload(msg, buf);
  Frame out;
  serialize_v1(header, M::kId, kLayout<M>.crc_extra, std::span(buf.data(), kLayout<M>.base_length), out);
  return out;
}

}  // namespace vdt::mavlink
