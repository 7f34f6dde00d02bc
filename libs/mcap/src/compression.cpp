#include "compression.hpp"

#include <lz4frame.h>
// For ZSTD_decompressBound (exported by libzstd, declared in its advanced section).
#define ZSTD_STATIC_LINKING_ONLY
#include <zstd.h>

#include <algorithm>
#include <cstring>

#include "vdt/mcap/error.hpp"

namespace vdt::mcap::detail {

std::optional<Compression> parse_compression(std::string_view name) {
  if (name.empty()) return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  return std::nullopt;
}

namespace {
// LZ4 cannot expand a byte into more than 255 (plus frame and block headers).
std::uint64_t max_lz4_output(std::size_t compressed) {
  return 255ull * compressed + 1024;
}

struct ZstdCDelete {
  void operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }
};
struct ZstdDDelete {
  void operator()(ZSTD_DCtx* c) const { ZSTD_freeDCtx(c); }
};
struct Lz4DDelete {
  void operator()(LZ4F_dctx* c) const { LZ4F_freeDecompressionContext(c); }
};
}  // namespace

struct ChunkCompressor::Contexts {
  std::unique_ptr<ZSTD_CCtx, ZstdCDelete> zstd;  // LZ4F_compressFrame needs no context of ours
};

ChunkCompressor::ChunkCompressor(Compression compression, int level)
    : compression_(compression), level_(level), ctx_(std::make_unique<Contexts>()) {
  if (compression_ == Compression::kZstd) {
    ctx_->zstd.reset(ZSTD_createCCtx());
    if (!ctx_->zstd) throw McapError(ErrorKind::kIo, "<zstd>", 0, "cannot create a zstd compression context");
  }
}

ChunkCompressor::~ChunkCompressor() = default;
ChunkCompressor::ChunkCompressor(ChunkCompressor&&) noexcept = default;
ChunkCompressor& ChunkCompressor::operator=(ChunkCompressor&&) noexcept = default;

std::size_t ChunkCompressor::compress(std::span<const std::uint8_t> in, Bytes& out) {
  const std::size_t at = out.size();
  switch (compression_) {
    case Compression::kNone:
      out.insert(out.end(), in.begin(), in.end());
      return in.size();
    case Compression::kZstd: {
      out.resize(at + ZSTD_compressBound(in.size()));
      const std::size_t n =
          ZSTD_compressCCtx(ctx_->zstd.get(), out.data() + at, out.size() - at, in.data(), in.size(), level_);
      if (ZSTD_isError(n)) throw McapError(ErrorKind::kIo, "<zstd>", 0, ZSTD_getErrorName(n));
      out.resize(at + n);
      return n;
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs{};
      prefs.compressionLevel = level_;
      prefs.frameInfo.contentSize = in.size();  // lets readers size their buffer from the frame alone
      out.resize(at + LZ4F_compressFrameBound(in.size(), &prefs));
      const std::size_t n =
          LZ4F_compressFrame(out.data() + at, out.size() - at, in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) throw McapError(ErrorKind::kIo, "<lz4>", 0, LZ4F_getErrorName(n));
      out.resize(at + n);
      return n;
    }
  }
  return 0;
}

struct ChunkDecompressor::Contexts {
  std::unique_ptr<ZSTD_DCtx, ZstdDDelete> zstd;
  std::unique_ptr<LZ4F_dctx, Lz4DDelete> lz4;

  ZSTD_DCtx* z() {
    if (!zstd) zstd.reset(ZSTD_createDCtx());
    return zstd.get();
  }
  LZ4F_dctx* l() {
    if (!lz4) {
      LZ4F_dctx* c = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&c, LZ4F_VERSION))) return nullptr;
      lz4.reset(c);
    }
    LZ4F_resetDecompressionContext(lz4.get());
    return lz4.get();
  }
};

ChunkDecompressor::ChunkDecompressor() : ctx_(std::make_unique<Contexts>()) {}
ChunkDecompressor::~ChunkDecompressor() = default;
ChunkDecompressor::ChunkDecompressor(ChunkDecompressor&&) noexcept = default;
ChunkDecompressor& ChunkDecompressor::operator=(ChunkDecompressor&&) noexcept = default;

void ChunkDecompressor::decompress(std::string_view compression, std::span<const std::uint8_t> in,
                                   std::uint64_t expected_size, Bytes& out, const std::string& file,
                                   std::uint64_t offset) {
  const auto kind = parse_compression(compression);
  if (!kind)
    throw McapError(ErrorKind::kUnknownCompression, file, offset,
                    "chunk compression '" + std::string(compression) + "' is not one of \"\", zstd, lz4");
  auto bad = [&](const std::string& why) {
    throw McapError(ErrorKind::kMalformed, file, offset, std::string(compression) + " chunk: " + why);
  };
  // Check the claimed size against the payload before allocating for it: a damaged size field must not
  // turn into a multi-gigabyte allocation.
  if (*kind == Compression::kNone && in.size() != expected_size)
    bad("uncompressed chunk holds " + std::to_string(in.size()) + " bytes, header says " +
        std::to_string(expected_size));
  if (*kind == Compression::kZstd) {
    const unsigned long long frame = ZSTD_getFrameContentSize(in.data(), in.size());
    if (frame == ZSTD_CONTENTSIZE_ERROR) bad("payload is not a zstd frame");
    if (frame != ZSTD_CONTENTSIZE_UNKNOWN && frame != expected_size)
      bad("zstd frame holds " + std::to_string(frame) + " bytes, header says " +
          std::to_string(expected_size));
    // A frame that does not state its size (a streamed one) still bounds it by its blocks: a 1 kB chunk
    // claiming 1.2 GB (found by the fuzzer) must be refused before the allocation, not after it.
    if (frame == ZSTD_CONTENTSIZE_UNKNOWN) {
      const unsigned long long bound = ZSTD_decompressBound(in.data(), in.size());
      if (bound == ZSTD_CONTENTSIZE_ERROR) bad("payload is not a complete zstd frame");
      if (expected_size > bound)
        bad("header claims " + std::to_string(expected_size) + " bytes from " + std::to_string(in.size()) +
            " compressed, beyond what its zstd blocks can hold (" + std::to_string(bound) + ")");
    }
  }
  if (*kind == Compression::kLz4 && expected_size > max_lz4_output(in.size()))
    bad("header claims " + std::to_string(expected_size) + " bytes from " + std::to_string(in.size()) +
        " compressed, beyond what LZ4 can expand to");
  out.resize(static_cast<std::size_t>(expected_size));
  switch (*kind) {
    case Compression::kNone:
      if (!in.empty()) std::memcpy(out.data(), in.data(), in.size());
      return;
    case Compression::kZstd: {
      const std::size_t n = ZSTD_decompressDCtx(ctx_->z(), out.data(), out.size(), in.data(), in.size());
      if (ZSTD_isError(n)) bad(ZSTD_getErrorName(n));
      if (n != expected_size)
        bad("decoded " + std::to_string(n) + " bytes, header says " + std::to_string(expected_size));
      return;
    }
    case Compression::kLz4: {
      LZ4F_dctx* d = ctx_->l();
      if (d == nullptr) bad("cannot create an LZ4 frame decompression context");
      std::size_t src_done = 0;
      std::size_t dst_done = 0;
      while (true) {
        std::size_t dst_size = out.size() - dst_done;
        std::size_t src_size = in.size() - src_done;
        const std::size_t hint =
            LZ4F_decompress(d, out.data() + dst_done, &dst_size, in.data() + src_done, &src_size, nullptr);
        if (LZ4F_isError(hint)) bad(LZ4F_getErrorName(hint));
        src_done += src_size;
        dst_done += dst_size;
        if (hint == 0) break;  // frame complete
        if (src_done == in.size() || (dst_size == 0 && src_size == 0)) bad("LZ4 frame ends early");
      }
      if (dst_done != expected_size)
        bad("decoded " + std::to_string(dst_done) + " bytes, header says " + std::to_string(expected_size));
      return;
    }
  }
}

Bytes ChunkDecompressor::decompress_prefix(std::string_view compression, std::span<const std::uint8_t> in,
                                           std::uint64_t max_size) {
  Bytes out;
  const auto kind = parse_compression(compression);
  if (!kind) return out;
  if (*kind == Compression::kNone) {
    out.assign(in.begin(), in.begin() + static_cast<std::ptrdiff_t>(std::min<std::uint64_t>(max_size, in.size())));
    return out;
  }
  if (*kind == Compression::kLz4) max_size = std::min<std::uint64_t>(max_size, max_lz4_output(in.size()));
  if (*kind == Compression::kZstd) {
    const unsigned long long frame = ZSTD_getFrameContentSize(in.data(), in.size());
    if (frame == ZSTD_CONTENTSIZE_ERROR) return out;
    if (frame != ZSTD_CONTENTSIZE_UNKNOWN) max_size = std::min<std::uint64_t>(max_size, frame);
  }
  // The payload is damaged, so neither the chunk's claimed size nor the codec's worst case says what will
  // decode: the buffer grows with what is produced (a 1 kB chunk claiming 2 GB allocated and cleared 2 GB, and
  // every LZ4 chunk 255 times its size, before a byte was decoded).
  std::size_t produced = 0;
  const auto make_room = [&] {
    if (produced < out.size()) return true;
    if (out.size() >= max_size) return false;
    const std::uint64_t grown = std::max<std::uint64_t>(64 * 1024, 2 * static_cast<std::uint64_t>(out.size()));
    out.resize(static_cast<std::size_t>(std::min<std::uint64_t>(grown, max_size)));
    return true;
  };
  if (*kind == Compression::kZstd) {
    ZSTD_DCtx* d = ctx_->z();
    ZSTD_DCtx_reset(d, ZSTD_reset_session_only);
    ZSTD_inBuffer src{in.data(), in.size(), 0};
    while (src.pos < src.size && make_room()) {
      ZSTD_outBuffer dst{out.data(), out.size(), produced};
      const std::size_t before_in = src.pos;
      const std::size_t r = ZSTD_decompressStream(d, &dst, &src);
      const bool progressed = src.pos != before_in || dst.pos != produced;
      produced = dst.pos;
      if (ZSTD_isError(r) || r == 0 || !progressed) break;
    }
  } else {
    LZ4F_dctx* d = ctx_->l();
    std::size_t src_done = 0;
    while (d != nullptr && src_done < in.size() && make_room()) {
      std::size_t dst_size = out.size() - produced;
      std::size_t src_size = in.size() - src_done;
      const std::size_t hint =
          LZ4F_decompress(d, out.data() + produced, &dst_size, in.data() + src_done, &src_size, nullptr);
      if (LZ4F_isError(hint)) break;
      src_done += src_size;
      produced += dst_size;
      if (hint == 0 || (src_size == 0 && dst_size == 0)) break;
    }
  }
  out.resize(produced);
  return out;
}

}  // namespace vdt::mcap::detail
