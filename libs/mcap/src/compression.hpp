#pragma once

// Chunk payload compression: "zstd" (one zstd frame), "lz4" (one LZ4 *frame*, not a raw block) or "".

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "vdt/mcap/records.hpp"

namespace vdt::mcap::detail {

std::optional<Compression> parse_compression(std::string_view name);

// Keeps the compression context alive between chunks so a closed chunk costs no allocation.
class ChunkCompressor {
 public:
  ChunkCompressor(Compression compression, int level);
  ~ChunkCompressor();
  ChunkCompressor(const ChunkCompressor&) = delete;
  ChunkCompressor& operator=(const ChunkCompressor&) = delete;
  ChunkCompressor(ChunkCompressor&&) noexcept;
  ChunkCompressor& operator=(ChunkCompressor&&) noexcept;

  // Appends the compressed form of `in` to `out`; returns the number of bytes appended.
  std::size_t compress(std::span<const std::uint8_t> in, Bytes& out);
  Compression compression() const { return compression_; }

 private:
  struct Contexts;
  Compression compression_;
  int level_;
  std::unique_ptr<Contexts> ctx_;
};

class ChunkDecompressor {
 public:
  ChunkDecompressor();
  ~ChunkDecompressor();
  ChunkDecompressor(const ChunkDecompressor&) = delete;
  ChunkDecompressor& operator=(const ChunkDecompressor&) = delete;
  ChunkDecompressor(ChunkDecompressor&&) noexcept;
  ChunkDecompressor& operator=(ChunkDecompressor&&) noexcept;

  // Decodes exactly `expected_size` bytes into `out` (replacing its content). Throws McapError naming
  // `file` and `offset` (of the chunk) for an unknown compression or a payload that does not decode to
  // exactly expected_size bytes.
  void decompress(std::string_view compression, std::span<const std::uint8_t> in, std::uint64_t expected_size,
                  Bytes& out, const std::string& file, std::uint64_t offset);

  // Best effort for damaged payloads (recovery reports): as many leading bytes as decode, at most max_size.
  Bytes decompress_prefix(std::string_view compression, std::span<const std::uint8_t> in,
                          std::uint64_t max_size);

 private:
  struct Contexts;
  std::unique_ptr<Contexts> ctx_;
};

}  // namespace vdt::mcap::detail
