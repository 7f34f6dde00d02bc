#include "vdt/mavlink/sender.hpp"

#include <string>

#include "vdt/mavlink/error.hpp"

namespace vdt::mavlink {

Sender::Sender(std::uint8_t sysid, std::uint8_t compid, std::optional<Signer> signer)
    : sysid_(sysid), compid_(compid), signer_(std::move(signer)) {
  if (sysid == 0 || compid == 0) {
    throw MavlinkError("Sender: sysid " + std::to_string(sysid) + " / compid " + std::to_string(compid) +
                       ": 0 is a broadcast address, not a valid source");
  }
}

void Sender::encode_raw(std::uint32_t msgid, std::uint8_t crc_extra, std::span<const std::uint8_t> payload,
                        Frame& out) {
  const FrameHeader header{seq_, sysid_, compid_, 0};
  serialize_v2(header, msgid, crc_extra, payload, signer_ ? &*signer_ : nullptr, out);
  seq_ = static_cast<std::uint8_t>(seq_ + 1U);  // wraps at 256 by definition
}

}  // namespace vdt::mavlink
