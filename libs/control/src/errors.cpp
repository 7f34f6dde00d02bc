#include "vdt/control/errors.hpp"

#include <cmath>
#include <sstream>

namespace vdt::control {

namespace {
std::string parameter_message(const std::string& parameter, double value, const std::string& reason) {
  std::ostringstream s;
  s << "control parameter " << parameter << " = " << value << ": " << reason;
  return s.str();
}
}  // namespace

ControlParameterError::ControlParameterError(const std::string& parameter, double value,
                                             const std::string& reason)
    : std::invalid_argument(parameter_message(parameter, value, reason)),
      parameter_(parameter),
      value_(value) {}

CommandError::CommandError(const std::string& command, const std::string& reason)
    : std::invalid_argument("control command " + command + ": " + reason) {}

void require_in(const std::string& parameter, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    std::ostringstream r;
    r << "must lie in [" << lo << ", " << hi << "]";
    throw ControlParameterError(parameter, value, r.str());
  }
}

}  // namespace vdt::control
