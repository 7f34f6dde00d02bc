#pragma once
// Typed errors of the PX4 stand-in: a parameter outside what PX4 accepts, named with its value and reason.
#include <stdexcept>
#include <string>

namespace vdt::px4sim {

class Px4ParameterError : public std::invalid_argument {
 public:
  Px4ParameterError(const std::string& parameter, double value, const std::string& reason);
  const std::string& parameter() const { return parameter_; }
  double value() const { return value_; }

 private:
  std::string parameter_;
  double value_;
};

}  // namespace vdt::px4sim
