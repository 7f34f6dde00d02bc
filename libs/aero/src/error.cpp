#include "vdt/aero/error.hpp"

#include <utility>

namespace vdt::aero {
namespace {

std::string compose(const std::string& file, const std::string& table, const std::string& reason) {
  std::string text = "AeroDB '" + (file.empty() ? std::string("<memory>") : file) + "'";
  if (!table.empty()) text += ", table '" + table + "'";
  return text + ": " + reason;
}

}  // namespace

AeroDbError::AeroDbError(std::string file, std::string table, std::string reason)
    : std::runtime_error(compose(file, table, reason)),
      file_(std::move(file)),
      table_(std::move(table)),
      reason_(std::move(reason)) {}

}  // namespace vdt::aero
