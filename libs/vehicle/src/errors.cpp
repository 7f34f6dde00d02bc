#include "vdt/vehicle/errors.hpp"

namespace vdt::vehicle {

VehicleParameterError::VehicleParameterError(std::string parameter, const std::string& value,
                                             const std::string& reason)
    : std::invalid_argument("vehicle parameter " + parameter + " = " + value + ": " + reason),
      parameter_(std::move(parameter)) {}

}  // namespace vdt::vehicle
