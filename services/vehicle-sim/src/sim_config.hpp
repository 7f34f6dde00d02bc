#pragma once
// The vehicle-sim configuration file (config/vehicle-sim.yaml): link, PX4 parameters, the "real aircraft"
// (vehicle parameter file, sensor noise, wind, actuator delay, telemetry latency) and the loop rates.
#include <filesystem>
#include <optional>

#include "vdt/config/config.hpp"
#include "vdt/dynamics/wind.hpp"
#include "vdt/mavlink_router/address.hpp"
#include "vdt/px4sim/params.hpp"
#include "vdt/px4sim/sensor_noise.hpp"

namespace vdt::vehicle_sim {

struct VehicleSimConfig {
  mavlink_router::Ipv4Address bind = mavlink_router::loopback(14580);  // PX4 SITL's offboard/API link
  double peer_timeout_s = 5.0;
  // A second link for a ground station, PX4 SITL's GCS link (18570; QGroundControl's side is 14550). Off
  // unless `gcs_link.enabled` or --gcs-port; it has its own peer, telemetry rates and mission transfers,
  // and shares the vehicle (commander, parameters, mission) with the offboard link.
  std::optional<mavlink_router::Ipv4Address> gcs_bind;
  px4sim::Px4Params px4{};
  std::optional<std::filesystem::path> vehicle_file;  // vdt::vehicle parameter file; none: the KP-2 defaults
  std::optional<std::filesystem::path> gains_file;    // vdt::control gains file; none: the tuned defaults
  std::optional<std::filesystem::path> signing_key_file;  // 64 hex digits
  bool signing_required = false;
  std::uint8_t signing_link_id = 0;
  double physics_rate_hz = 250.0;
  double speed = 1.0;  // simulated seconds per wall-clock second
  double actuator_delay_s = 0.0;
  double telemetry_latency_s = 0.0;
  px4sim::SensorNoiseParams noise{};
  dynamics::WindOptions wind{};
  double initial_soc = 0.9;
  double initial_heading_rad = 0.0;
};

// Reads `vehicle_sim` from the document root (absent: every default). Throws config::ConfigError with file,
// line and key.
VehicleSimConfig read_vehicle_sim_config(const config::Node& root);

}  // namespace vdt::vehicle_sim
