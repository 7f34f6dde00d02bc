#include "vdt/propulsion/errors.hpp"

#include <sstream>

namespace vdt::propulsion {
namespace {

std::string describe(const char* kind, const std::string& name, double value, const std::string& reason) {
  std::ostringstream s;
  s.precision(10);
  s << "vdt::propulsion: " << kind << " '" << name << "' = " << value << " rejected: " << reason;
  return s.str();
}

}  // namespace

ParameterError::ParameterError(std::string parameter, double value, const std::string& reason)
    : std::invalid_argument(describe("parameter", parameter, value, reason)),
      parameter_(std::move(parameter)),
      value_(value) {}

InputError::InputError(std::string input, double value, const std::string& reason)
    : std::invalid_argument(describe("input", input, value, reason)),
      input_(std::move(input)),
      value_(value) {}

}  // namespace vdt::propulsion
