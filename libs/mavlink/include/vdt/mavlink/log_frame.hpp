#pragma once

// Frames as they may be written to logs: without the signature block. A signature in a log is useless to a
// reader and helps an attacker who later gets the log (known plaintext/signature pairs); the key itself is
// never reachable from a Frame.

#include <optional>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/message_table.hpp"
#include "vdt/mavlink/messages.hpp"

namespace vdt::mavlink {

// The frame with the signed flag cleared, the 13-byte block removed and the CRC recomputed (the flag is
// covered by it). Unsigned frames are returned as they are. nullopt for a signed frame whose id is not in
// `table`: without its CRC_EXTRA the CRC cannot be recomputed, and the caller should log the header only.
std::optional<Frame> without_signature(const Frame& frame, const MessageTable& table = kCommonMessages);

}  // namespace vdt::mavlink
