#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace vdt::mavlink {

// CRC-16/MCRF4XX, the checksum MAVLink calls "X.25". Check value: crc_x25("123456789") == 0x6F91.
inline constexpr std::uint16_t kCrcInit = 0xFFFF;

constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) noexcept {
  auto tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFFU));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4U));
  return static_cast<std::uint16_t>((crc >> 8U) ^ (static_cast<unsigned>(tmp) << 8U) ^
                                    (static_cast<unsigned>(tmp) << 3U) ^ (static_cast<unsigned>(tmp) >> 4U));
}

namespace detail {
// One step depends on (byte ^ crc) & 0xFF only, besides the shift: tabulating it gives the same CRC with one
// lookup per byte instead of the shift chain (about twice as fast on the frame hot path).
constexpr std::array<std::uint16_t, 256> make_crc_table() noexcept {
  std::array<std::uint16_t, 256> t{};
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = crc_accumulate(static_cast<std::uint8_t>(i), 0);
  }
  return t;
}
inline constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();
}  // namespace detail

constexpr std::uint16_t crc_x25(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrcInit) noexcept {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc >> 8U) ^ detail::kCrcTable[(b ^ crc) & 0xFFU]);
  }
  return crc;
}

constexpr std::uint16_t crc_x25(std::string_view text, std::uint16_t crc = kCrcInit) noexcept {
  for (const char c : text) {
    crc = crc_accumulate(static_cast<std::uint8_t>(c), crc);
  }
  return crc;
}

}  // namespace vdt::mavlink
