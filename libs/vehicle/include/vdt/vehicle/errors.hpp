#pragma once

#include <stdexcept>
#include <string>

namespace vdt::vehicle {

// A vehicle parameter (struct or file) the model cannot use; the message names the parameter, its value and
// why.
class VehicleParameterError : public std::invalid_argument {
 public:
  VehicleParameterError(std::string parameter, const std::string& value, const std::string& reason);
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace vdt::vehicle
