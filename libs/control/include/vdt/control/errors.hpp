#pragma once
// Typed errors of the autopilot: a bad parameter (gains file, constructor) and a bad command (setpoint).
#include <stdexcept>
#include <string>
#include <string_view>

namespace vdt::control {

class ControlParameterError : public std::invalid_argument {
 public:
  ControlParameterError(const std::string& parameter, double value, const std::string& reason);
  // `value` in `unit`, the unit the parameter's key is written in ("deg/s" for a *_deg_s key).
  ControlParameterError(const std::string& parameter, double value, std::string_view unit,
                        const std::string& reason);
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

}  // namespace vdt::control
