#pragma once

#include <filesystem>

#include "vdt/config/config.hpp"
#include "vdt/vehicle/parameters.hpp"

namespace vdt::vehicle {

// Reads a vehicle parameter file (config/vehicles/kp2.yaml is the reference). Every key is optional; a
// missing key keeps the KP-2 default, so a variant file lists only what differs. Out-of-range values throw
// config::ConfigError naming file, line and key; inconsistent sets throw VehicleParameterError.
Kp2Parameters load_kp2_parameters(const config::Node& root);
// Loads the file, reads it with load_kp2_parameters and rejects any key that was not read (typos).
Kp2Parameters load_kp2_parameters_file(const std::filesystem::path& file);

}  // namespace vdt::vehicle
