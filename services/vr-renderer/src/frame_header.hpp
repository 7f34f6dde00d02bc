// The header before each JPEG on the renderer's WebSocket, 80 bytes little-endian (services/console/web/stream.mjs
// reads it; a reader takes the JPEG from the header size it names, so fields can be added at the end):
//    0 "VDTF"             4 version (2)         6 header size (80)     8 frame number      12 state sequence
//   16 state stamp (ns)  24 sent (ns)          32 width  34 height    36 flags (bit 0: stereo side by side,
//   bit 1: drawn with a headset pose)           38 reserved
//   40 picked (ns): the scene was taken for this frame   48 rendered (ns): GL read-back done
//   56 encoded (ns): JPEG done                           64 the headset orientation drawn with, float32 x, y, z, w
// Stamps are wall-clock ns since the epoch (the clock of the state stamps and of the browser on the same host):
// the page splits state-to-photon into its stages with them.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>

#include "vdt/render/frame_pipeline.hpp"

namespace vdt::vr_renderer {

inline constexpr std::size_t kFrameHeaderBytes = 80;

struct FrameHeader {
  std::uint32_t frame = 0;
  std::uint32_t state_sequence = 0;
  std::int64_t state_stamp_ns = 0;
  std::int64_t sent_ns = 0;
  std::uint16_t width = 0, height = 0;
  bool stereo = false;
  bool head = false;
  render::FrameStamps stamps;
  float head_xyzw[4] = {0, 0, 0, 1};
};

inline void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

inline void append_header(std::string& out, const FrameHeader& h) {
  out.append("VDTF");
  put_le(out, 2, 2);
  put_le(out, kFrameHeaderBytes, 2);
  put_le(out, h.frame, 4);
  put_le(out, h.state_sequence, 4);
  put_le(out, static_cast<std::uint64_t>(h.state_stamp_ns), 8);
  put_le(out, static_cast<std::uint64_t>(h.sent_ns), 8);
  put_le(out, h.width, 2);
  put_le(out, h.height, 2);
  put_le(out, (h.stereo ? 1 : 0) | (h.head ? 2 : 0), 2);
  put_le(out, 0, 2);
  put_le(out, static_cast<std::uint64_t>(h.stamps.picked_ns), 8);
  put_le(out, static_cast<std::uint64_t>(h.stamps.rendered_ns), 8);
  put_le(out, static_cast<std::uint64_t>(h.stamps.encoded_ns), 8);
  for (float f : h.head_xyzw) put_le(out, std::bit_cast<std::uint32_t>(f), 4);
}

}  // namespace vdt::vr_renderer
