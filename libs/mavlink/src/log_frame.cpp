#include "vdt/mavlink/log_frame.hpp"

#include <algorithm>

#include "vdt/mavlink/crc.hpp"

namespace vdt::mavlink {

std::optional<Frame> without_signature(const Frame& frame, const MessageTable& table) {
  if (!frame.is_signed()) {
    return frame;
  }
  const MessageInfo* info = table.find(frame.msgid());
  if (info == nullptr) {
    return std::nullopt;
  }
  Frame out = frame;
  out.raw[2] = static_cast<std::uint8_t>(out.raw[2] & ~kIncompatSigned);
  const std::size_t len = out.payload_length();
  std::uint16_t crc = crc_x25(std::span<const std::uint8_t>(out.raw.data() + 1, kHeaderLenV2 - 1 + len));
  crc = crc_accumulate(info->crc_extra, crc);
  out.raw[kHeaderLenV2 + len] = static_cast<std::uint8_t>(crc & 0xFFU);
  out.raw[kHeaderLenV2 + len + 1] = static_cast<std::uint8_t>(crc >> 8U);
  const std::size_t size = kHeaderLenV2 + len + kChecksumLen;
  std::fill(out.raw.begin() + static_cast<std::ptrdiff_t>(size), out.raw.end(), std::uint8_t{0});
  out.size = static_cast<std::uint16_t>(size);
  out.signature_checked = false;
  return out;
}

}  // namespace vdt::mavlink
