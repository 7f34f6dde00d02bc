#pragma once
// Typed errors of the propulsion library: every message names the offending parameter or input and its value.

#include <stdexcept>
#include <string>

namespace vdt::propulsion {

// A parameter struct holds a value the model cannot work with (negative time constant, non-monotonic
// table...).
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string parameter, double value, const std::string& reason);
  const std::string& parameter() const noexcept { return parameter_; }
  double value() const noexcept { return value_; }

 private:
  std::string parameter_;
  double value_;
};

// A run-time input (throttle, velocity, density...) is not finite or outside its physical domain.
class InputError : public std::invalid_argument {
 public:
  InputError(std::string input, double value, const std::string& reason);
  const std::string& input() const noexcept { return input_; }
  double value() const noexcept { return value_; }

 private:
  std::string input_;
  double value_;
};

}  // namespace vdt::propulsion
