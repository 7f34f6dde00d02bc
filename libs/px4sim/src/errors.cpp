#include "vdt/px4sim/errors.hpp"

#include <sstream>

namespace vdt::px4sim {

namespace {
std::string message(const std::string& parameter, double value, const std::string& reason) {
  std::ostringstream o;
  o << "PX4 parameter " << parameter << " = " << value << ": " << reason;
  return o.str();
}
}  // namespace

Px4ParameterError::Px4ParameterError(const std::string& parameter, double value, const std::string& reason)
    : std::invalid_argument(message(parameter, value, reason)), parameter_(parameter), value_(value) {}

}  // namespace vdt::px4sim
