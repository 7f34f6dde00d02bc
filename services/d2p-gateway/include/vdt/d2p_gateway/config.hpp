#pragma once

// The d2p-gateway's configuration (config/d2p-gateway.yaml, section d2p_gateway): the vehicles and their
// aircraft endpoints, and the settings every vehicle's bridge shares. Every value is checked; a bad one stops
// the start with file, line, key and reason (config::ConfigError).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vdt/config/config.hpp"
#include "vdt/d2p/bridge.hpp"
#include "vdt/mavlink_router/address.hpp"

namespace vdt::d2p_gateway {

struct VehicleEndpoint {
  std::string vehicle_id;
  mavlink_router::Ipv4Address aircraft;  // where setpoints go (a client socket; the aircraft locks onto us)
  std::uint8_t aircraft_system = 1;
  std::uint8_t aircraft_component = 1;
};

struct GatewayConfig {
  std::vector<VehicleEndpoint> vehicles;
  d2p::BridgeConfig bridge;  // shared settings; vehicle id and aircraft ids are filled per vehicle
  d2p::DisengageAction disengage_action = d2p::DisengageAction::hold;  // at shutdown while engaged
  std::string twin_service = "flight-dynamics";
  double link_status_rate_hz = 2.0;
  int realtime_priority = 0;  // stream, receive and twin hand-over threads at SCHED_FIFO (vdt/app/realtime.hpp); 0: no
  bool allow_remote = false;
  std::optional<std::filesystem::path> signing_key_file;  // every vehicle's, unless it has its own:
  std::map<std::string, std::filesystem::path> vehicle_key_files;  // vehicles[].signing.key_file by vehicle_id

  [[nodiscard]] d2p::BridgeConfig bridge_for(const VehicleEndpoint& v) const;
};

// Reads d2p_gateway from the root; a missing section gives the defaults (one vehicle kp2-1 at 127.0.0.1:14580).
GatewayConfig read_config(const config::Node& root);

}  // namespace vdt::d2p_gateway
