#pragma once

// Little-endian field encoding shared by the writer, the reader and recovery (MCAP "Serialization" section).

#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include "vdt/mcap/error.hpp"
#include "vdt/mcap/records.hpp"

namespace vdt::mcap::detail {

class ByteWriter {
 public:
  explicit ByteWriter(Bytes& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { put_le(v, 2); }
  void u32(std::uint32_t v) { put_le(v, 4); }
  void u64(std::uint64_t v) { put_le(v, 8); }
  void raw(std::span<const std::uint8_t> bytes) { out_.insert(out_.end(), bytes.begin(), bytes.end()); }
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void bytes32(std::span<const std::uint8_t> b) {
    u32(static_cast<std::uint32_t>(b.size()));
    raw(b);
  }
  void bytes64(std::span<const std::uint8_t> b) {
    u64(b.size());
    raw(b);
  }
  void string_map(const KeyValueMap& m);
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m);

  // Opcode and a length placeholder; end_record() fills the length once the content is written.
  std::size_t begin_record(Opcode op) {
    u8(static_cast<std::uint8_t>(op));
    const std::size_t at = out_.size();
    u64(0);
    return at;
  }
  void end_record(std::size_t length_at) { patch_u64(length_at, out_.size() - length_at - 8); }
  void patch_u64(std::size_t at, std::uint64_t v) {
    for (int i = 0; i < 8; ++i)
      out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }

  std::size_t size() const { return out_.size(); }

 private:
  void put_le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  Bytes& out_;
};

// Reads fields from a span; every overrun throws McapError(kTruncated) naming the absolute file offset.
class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> bytes, const std::string& file, std::uint64_t base_offset)
      : bytes_(bytes), file_(file), base_(base_offset) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(get_le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get_le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get_le(4)); }
  std::uint64_t u64() { return get_le(8); }
  std::span<const std::uint8_t> take(std::uint64_t n, const char* what) {
    need(n, what);
    auto s = bytes_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return s;
  }
  std::string string(const char* what) {
    const std::uint32_t n = u32();
    auto s = take(n, what);
    return std::string(reinterpret_cast<const char*>(s.data()), s.size());
  }
  Bytes bytes32(const char* what) {
    auto s = take(u32(), what);
    return Bytes(s.begin(), s.end());
  }
  std::span<const std::uint8_t> bytes64(const char* what) { return take(u64(), what); }
  KeyValueMap string_map(const char* what);
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(const char* what);

  std::uint64_t remaining() const { return bytes_.size() - pos_; }
  std::size_t position() const { return pos_; }
  std::span<const std::uint8_t> consumed_since(std::size_t start) const {
    return bytes_.subspan(start, pos_ - start);
  }
  std::uint64_t file_offset() const { return base_ + pos_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(ErrorKind kind, const std::string& reason) const {
    throw McapError(kind, file_, file_offset(), reason);
  }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > bytes_.size() - pos_)
      fail(ErrorKind::kTruncated, std::string(what) + " needs " + std::to_string(n) + " bytes, " +
                                      std::to_string(bytes_.size() - pos_) + " left");
  }
  std::uint64_t get_le(int n) {
    need(static_cast<std::uint64_t>(n), "integer field");
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(bytes_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
    pos_ += static_cast<std::size_t>(n);
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  const std::string& file_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

inline std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

}  // namespace vdt::mcap::detail
