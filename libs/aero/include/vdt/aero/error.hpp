#pragma once

#include <stdexcept>
#include <string>

namespace vdt::aero {

// Every defect found in an aerodynamic database (file or in-memory construction) is reported with this type.
// The message names the file (or "<memory>"), the table when one is concerned, and the reason.
class AeroDbError : public std::runtime_error {
 public:
  AeroDbError(std::string file, std::string table, std::string reason);

  const std::string& file() const noexcept { return file_; }
  const std::string& table() const noexcept { return table_; }
  const std::string& reason() const noexcept { return reason_; }

  // The same error attributed to a file, for defects found while building from a file's content.
  AeroDbError in_file(std::string file) const { return {std::move(file), table_, reason_}; }

 private:
  std::string file_;
  std::string table_;
  std::string reason_;
};

}  // namespace vdt::aero
