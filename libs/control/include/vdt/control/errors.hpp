#pragma once
// Typed errors of the autopilot: a bad parameter (gains file, constructor) and a bad command (setpoint).
#include <stdexcept>
#include <string>

namespace vdt::control {

class ControlParameterError : public std::invalid_argument {
 public:
  ControlParameterError(const std::string& parameter, double value, const std::string& reason);
  const std::string& parameter() const { return parameter_; }
  double value() const { return value_; }

 private:
  std::string parameter_;
  double value_;
};

class CommandError : public std::invalid_argument {
 public:
  CommandError(const std::string& command, const std::string& reason);
};

// Throws ControlParameterError unless lo <= value <= hi (and value is finite).
void require_in(const std::string& parameter, double value, double lo, double hi);

}  // namespace vdt::control
