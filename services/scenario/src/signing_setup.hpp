#pragma once
// A signed flight (scenario.signing: true, docs/MAVLINK.md "Signing"): a fresh MAVLink signing key in the run
// directory for the aircraft, given to both sides: vehicle-sim (signing required, the key as its stored key)
// and the gateway (vehicles[].signing.key_file). The shipped configs stay as they are; copies are written.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

namespace vdt::scenario {

// RUN/signing/<vehicle_id>.key (the folder mode 700, the file 600).
std::filesystem::path signing_key_path(const std::filesystem::path& run_dir, const std::string& vehicle_id);

// Makes the key and writes RUN/vehicle-sim.yaml: `vehicle_sim_config` with signing required and that key
// (its relative paths made absolute). Returns the copy's path.
std::filesystem::path write_signed_vehicle_sim_config(const std::filesystem::path& vehicle_sim_config,
                                                      const std::filesystem::path& run_dir,
                                                      const std::string& vehicle_id);

// The gateway's vehicle entry signs with the run's key.
void sign_gateway_vehicle(YAML::Node vehicle, const std::filesystem::path& run_dir, const std::string& vehicle_id);

}  // namespace vdt::scenario
