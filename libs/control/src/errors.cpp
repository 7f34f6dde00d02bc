#include "vdt/control/errors.hpp"

#include <sstream>

namespace vdt::control {

namespace {
std::string parameter_message(const std::string& parameter, double value, std::string_view unit,
                              const std::string& reason) {
  std::ostringstream s;
  s << "control parameter " << parameter << " = " << value;
  if (!unit.empty() && unit != "-") s << " " << unit;
  s << ": " << reason;
  return s.str();
}
}  // namespace

ControlParameterError::ControlParameterError(const std::string& parameter, double value,
                                             const std::string& reason)
    : ControlParameterError(parameter, value, "", reason) {}

ControlParameterError::ControlParameterError(const std::string& parameter, double value,
                                             std::string_view unit, const std::string& reason)
    : std::invalid_argument(parameter_message(parameter, value, unit, reason)),
      parameter_(parameter),
      value_(value) {}

CommandError::CommandError(const std::string& command, const std::string& reason)
    : std::invalid_argument("control command " + command + ": " + reason) {}

}  // namespace vdt::control
