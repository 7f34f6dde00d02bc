#include "vdt/mavlink/serialize.hpp"

#include <cstring>
#include <string>

#include "vdt/mavlink/crc.hpp"
#include "vdt/mavlink/error.hpp"

namespace vdt::mavlink {
namespace {

void check_payload(std::span<const std::uint8_t> payload, std::uint32_t msgid) {
  if (payload.size() > kMaxPayloadLen) {
    throw MavlinkError("serialize: payload of message " + std::to_string(msgid) + " is " +
                       std::to_string(payload.size()) + " bytes, more than 255");
  }
}

void write_checksum(Frame& out, std::size_t header_len, std::size_t len, std::uint8_t crc_extra) {
  std::uint16_t crc = crc_x25(std::span<const std::uint8_t>(out.raw.data() + 1, header_len - 1 + len));
  crc = crc_accumulate(crc_extra, crc);
  out.raw[header_len + len] = static_cast<std::uint8_t>(crc & 0xFFU);
  out.raw[header_len + len + 1] = static_cast<std::uint8_t>(crc >> 8U);
}

}  // namespace

void serialize_v2(const FrameHeader& header, std::uint32_t msgid, std::uint8_t crc_extra,
                  std::span<const std::uint8_t> payload, Signer* signer, Frame& out) {
  check_payload(payload, msgid);
  if (msgid > 0xFFFFFFU) {
    throw MavlinkError("serialize: message id " + std::to_string(msgid) + " does not fit 24 bits");
  }
  const std::size_t len = truncated_length(payload);
  out.raw[0] = kStxV2;
  out.raw[1] = static_cast<std::uint8_t>(len);
  out.raw[2] = signer != nullptr ? kIncompatSigned : 0;
  out.raw[3] = header.compat_flags;
  out.raw[4] = header.seq;
  out.raw[5] = header.sysid;
  out.raw[6] = header.compid;
  out.raw[7] = static_cast<std::uint8_t>(msgid & 0xFFU);
  out.raw[8] = static_cast<std::uint8_t>((msgid >> 8U) & 0xFFU);
  out.raw[9] = static_cast<std::uint8_t>((msgid >> 16U) & 0xFFU);
  if (len > 0) {
    std::memcpy(out.raw.data() + kHeaderLenV2, payload.data(), len);
  }
  write_checksum(out, kHeaderLenV2, len, crc_extra);
  out.size = static_cast<std::uint16_t>(kHeaderLenV2 + len + kChecksumLen);
  out.crc_checked = true;
  out.signature_checked = false;
  if (signer != nullptr) {
    signer->append_signature(out);
  }
}

void serialize_v1(const FrameHeader& header, std::uint32_t msgid, std::uint8_t crc_extra,
                  std::span<const std::uint8_t> payload, Frame& out) {
  check_payload(payload, msgid);
  if (msgid > 0xFFU) {
    throw MavlinkError("serialize: message id " + std::to_string(msgid) + " cannot be sent as MAVLink 1");
  }
  const std::size_t len = payload.size();
  out.raw[0] = kStxV1;
  out.raw[1] = static_cast<std::uint8_t>(len);
  out.raw[2] = header.seq;
  out.raw[3] = header.sysid;
  out.raw[4] = header.compid;
  out.raw[5] = static_cast<std::uint8_t>(msgid);
  if (len > 0) {
    std::memcpy(out.raw.data() + kHeaderLenV1, payload.data(), len);
  }
  write_checksum(out, kHeaderLenV1, len, crc_extra);
  out.size = static_cast<std::uint16_t>(kHeaderLenV1 + len + kChecksumLen);
  out.crc_checked = true;
  out.signature_checked = false;
}

}  // namespace vdt::mavlink
