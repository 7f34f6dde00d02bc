#include "vdt/mcap/error.hpp"

#include <utility>

namespace vdt::mcap {

std::string_view to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::kBadMagic:
      return "bad magic";
    case ErrorKind::kTruncated:
      return "truncated";
    case ErrorKind::kCrcMismatch:
      return "CRC mismatch";
    case ErrorKind::kUnknownCompression:
      return "unknown compression";
    case ErrorKind::kMalformed:
      return "malformed";
    case ErrorKind::kIo:
      return "I/O error";
    case ErrorKind::kInvalidArgument:
      return "invalid argument";
  }
  return "unknown error";
}

namespace {
std::string compose(ErrorKind kind, const std::string& file, std::uint64_t offset,
                    const std::string& reason) {
  return "mcap: " + file + " at offset " + std::to_string(offset) + ": " + std::string(to_string(kind)) +
         ": " + reason;
}
}  // namespace

McapError::McapError(ErrorKind kind, std::string file, std::uint64_t offset, std::string reason)
    : std::runtime_error(compose(kind, file, offset, reason)),
      kind_(kind),
      file_(std::move(file)),
      offset_(offset),
      reason_(std::move(reason)) {}

}  // namespace vdt::mcap
