#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace vdt::hash {

// FIPS 180-4 SHA-256, self-contained so that MAVLink signing and AeroDB checksums need no crypto library. Incremental: update() any
// number of times, then finish() once. No heap use, so it can run on the per-frame hot path.
class Sha256 {
 public:
  static constexpr std::size_t kDigestSize = 32;
  using Digest = std::array<std::uint8_t, kDigestSize>;

  Sha256() noexcept;
  void update(std::span<const std::uint8_t> bytes) noexcept;
  void update(std::string_view text) noexcept;
  // Pads, returns the digest and leaves the object in an unspecified state (construct a new one to reuse).
  Digest finish() noexcept;

 private:
  void compress(const std::uint8_t* block) noexcept;

  std::array<std::uint32_t, 8> state_{};
  std::array<std::uint8_t, 64> block_{};
  std::size_t block_used_ = 0;
  std::uint64_t total_bytes_ = 0;
};

Sha256::Digest sha256(std::span<const std::uint8_t> bytes) noexcept;
Sha256::Digest sha256(std::string_view text) noexcept;

// Lowercase hexadecimal, two digits a byte.
std::string to_hex(std::span<const std::uint8_t> bytes);
std::string sha256_hex(std::span<const std::uint8_t> bytes);
std::string sha256_hex(std::string_view text);

}  // namespace vdt::hash
