// The databases aerodb-service offers: each configured file validated (format, schema, checksum) and
// summarised as an announcement; files are re-checked when they change on disk.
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
};

struct Entry {
  Source source;
  std::filesystem::file_time_type mtime{};
  uintmax_t size = 0;
  std::optional<msg::AeroDbAnnouncement> announcement;  // empty while the file is invalid
  std::string error;                                    // why the file is invalid
};

// Validates one file; the announcement on success, the loader's error text otherwise.
Entry inspect(const Source& source);

// True when the file's size or modification time differ from what entry saw.
bool changed_on_disk(const Entry& entry);

}  // namespace vdt::aerodb_service
