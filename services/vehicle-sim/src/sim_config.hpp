#pragma once
// The vehicle-sim configuration file (config/vehicle-sim.yaml): link, PX4 parameters, the "real aircraft"
// (vehicle parameter file, sensor noise, wind, actuator delay, telemetry latency) and the loop rates.
#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Core>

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
  bool signing_trusted_gcs = false;  // the GCS link is PX4's USB: SETUP_SIGNING accepted there (docs/MAVLINK.md)
  double physics_rate_hz = 250.0;
  double speed = 1.0;  // simulated seconds per wall-clock second
  double actuator_delay_s = 0.0;
  double telemetry_latency_s = 0.0;
  px4sim::SensorNoiseParams noise{};
  dynamics::WindOptions wind{};
  double initial_soc = 0.9;
  double initial_heading_rad = 0.0;
  Eigen::Vector3d initial_position_ned{0.0, 0.0, 0.0};  // on the ground here (down ignored); all share one origin
};

// Several aircraft in one process, as PX4's multi-vehicle SITL runs them: instance i (0-based) gets
// MAV_SYS_ID = base + i * sysid_step and its own UDP port base + i * port_step (or, with shared_link, all on
// the one port, told apart by their system ids), and spawns at base position + i * spawn_step_ned. Each has
// its own commander (Offboard state, failsafe), parameters, noise and turbulence seeds (base + i).
struct InstancesConfig {
  int count = 1;
  int sysid_step = 1;
  int port_step = 1;
  bool shared_link = false;
  Eigen::Vector3d spawn_step_ned{0.0, 0.0, 0.0};
};

// `vehicles:` entries: what one instance does differently (any of px4, signing, initial, telemetry noise seed).
struct InstanceOverride {
  int instance = 0;
  std::optional<px4sim::Px4Params> px4;  // the base parameters with the entry's on top; sysid as given or base + i
  bool sysid_given = false;
  std::optional<std::filesystem::path> signing_key_file;
  std::optional<bool> signing_required;
  std::optional<std::uint8_t> signing_link_id;
  bool signing_off = false;
  std::optional<Eigen::Vector3d> initial_position_ned;
};

struct FleetConfig {
  VehicleSimConfig base;
  InstancesConfig instances;
  std::vector<InstanceOverride> overrides;
};

// Reads `vehicle_sim` from the document root (absent: every default). Throws config::ConfigError with file,
// line and key.
VehicleSimConfig read_vehicle_sim_config(const config::Node& root);

// The same and `vehicle_sim.instances` / `vehicle_sim.vehicles` (absent: one instance, the base).
FleetConfig read_fleet_config(const config::Node& root);

// Instance i's configuration (0 <= i < instances.count). Throws std::invalid_argument when the count makes a
// system id pass 255 or a port pass 65535 (the message names which).
VehicleSimConfig instance_config(const FleetConfig& fleet, int i);
// Checks every instance of the fleet as instance_config would; throws std::invalid_argument.
void validate_instances(const FleetConfig& fleet);

}  // namespace vdt::vehicle_sim
