#pragma once

#include <cstdint>
#include <span>

namespace vdt::mcap {

// CRC-32 as used by MCAP (IEEE 802.3, reflected polynomial 0xEDB88320, the zlib crc32()).
// Incremental: Crc32 c; c.update(a); c.update(b); c.value() == crc32(a + b).
class Crc32 {
 public:
  void update(std::span<const std::uint8_t> bytes) noexcept;
  std::uint32_t value() const noexcept { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

}  // namespace vdt::mcap
