#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vdt::mcap {

enum class ErrorKind {
  kBadMagic,            // file does not start (or end) with the MCAP magic
  kTruncated,           // a record or field runs past the end of the file or of its parent record
  kCrcMismatch,         // chunk, attachment, data-section or summary CRC does not match the bytes
  kUnknownCompression,  // chunk compression is not "", "zstd" or "lz4"
  kMalformed,           // a field holds an impossible value (bad opcode, unknown channel, bad offset)
  kIo,                  // the operating system refused an open/read/write/sync
  kInvalidArgument,     // the caller passed something the format cannot hold (unknown channel id, ...)
};

std::string_view to_string(ErrorKind kind);

// Every failure of the library: names the file, the byte offset where the problem was found and the reason.
class McapError : public std::runtime_error {
 public:
  McapError(ErrorKind kind, std::string file, std::uint64_t offset, std::string reason);

  ErrorKind kind() const noexcept { return kind_; }
  const std::string& file() const noexcept { return file_; }
  std::uint64_t offset() const noexcept { return offset_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  ErrorKind kind_;
  std::string file_;
  std::uint64_t offset_;
  std::string reason_;
};

}  // namespace vdt::mcap
