// The databases aerodb-service offers: each configured file validated (format, schema, checksum) and
// summarised as an announcement, its bytes kept as they were validated (what is offered is what was checked);
// files are re-checked when they change on disk.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vdt/msg/reflect.hpp"

namespace vdt::aerodb_service {

struct Source {
  std::filesystem::path path;
  bool active = false;
  bool optional = false;  // a missing file is not offered and not an error (e.g. a database made at build time)
};

// One validated database: its announcement and the exact bytes that were validated.
struct Offer {
  msg::AeroDbAnnouncement announcement;
  std::string bytes;
};

struct Inspection {
  std::filesystem::file_time_type mtime{};
  uintmax_t size = 0;
  bool missing = false;
  std::optional<Offer> offer;  // empty when the file is missing or invalid
  std::string error;           // why the file is invalid
};

// Reads the file once and validates those bytes.
Inspection inspect(const Source& source);

// True when the file's size, modification time or presence differ from what was seen.
bool changed_on_disk(const Source& source, const Inspection& seen);

// The content sample of an offer.
msg::AeroDbContent content_of(const Offer& offer);

}  // namespace vdt::aerodb_service
