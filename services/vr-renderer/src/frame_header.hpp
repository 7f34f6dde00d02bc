// The header before each JPEG on the renderer's WebSocket, 40 bytes little-endian (services/console/web/stream.mjs
// reads it): "VDTF", version, header size, frame number, state sequence, state stamp (ns), send stamp (ns),
// width, height, flags (bit 0: stereo side by side), reserved.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

namespace vdt::vr_renderer {

inline constexpr std::size_t kFrameHeaderBytes = 40;

struct FrameHeader {
  std::uint32_t frame = 0;
  std::uint32_t state_sequence = 0;
  std::int64_t state_stamp_ns = 0;
  std::int64_t sent_ns = 0;
  std::uint16_t width = 0, height = 0;
  bool stereo = false;
};

inline void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

inline void append_header(std::string& out, const FrameHeader& h) {
  out.append("VDTF");
  put_le(out, 1, 2);
  put_le(out, kFrameHeaderBytes, 2);
  put_le(out, h.frame, 4);
  put_le(out, h.state_sequence, 4);
  put_le(out, static_cast<std::uint64_t>(h.state_stamp_ns), 8);
  put_le(out, static_cast<std::uint64_t>(h.sent_ns), 8);
  put_le(out, h.width, 2);
  put_le(out, h.height, 2);
  put_le(out, h.stereo ? 1 : 0, 2);
  put_le(out, 0, 2);
}

}  // namespace vdt::vr_renderer
