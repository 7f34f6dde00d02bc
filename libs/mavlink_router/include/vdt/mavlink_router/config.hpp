#pragma once

// The router's configuration and its reading from YAML (section `mavlink_router`, see
// config/mavlink-router.yaml). Every bad value is a vdt::config::ConfigError naming file, line, key and
// reason; an address outside 127.0.0.0/8 is refused unless the endpoint says `allow_remote: true`, so a
// typo cannot send vehicle commands onto a real network.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "vdt/config/config.hpp"
#include "vdt/mavlink_router/address.hpp"
#include "vdt/mavlink_router/filter.hpp"

namespace vdt::mavlink_router {

enum class EndpointMode : std::uint8_t {
  server,  // binds `address`, locks onto the first sender and replies there
  client,  // sends to `address`; accepts datagrams only from it
};

struct EndpointConfig {
  std::string name;
  EndpointMode mode = EndpointMode::client;
  Ipv4Address address{};  // server: the local bind address (port 0: any free port); client: the remote peer
  bool allow_remote = false;
  MsgIdFilter filter;  // what this endpoint is sent
  // Server: a locked peer silent this long may be replaced by the next sender.
  std::chrono::nanoseconds peer_timeout = std::chrono::seconds(5);
  // Client: also accept datagrams from another host that sends from the peer's port (a remote aircraft that
  // answers from another of its addresses). Not read from YAML; the gateway sets it with its allow_remote.
  bool client_match_port_only = false;
};

inline constexpr std::size_t kMaxEndpointsInConfig = 64;  // the routing masks are 64 bits

struct RouterConfig {
  std::vector<EndpointConfig> endpoints;
  std::chrono::nanoseconds stats_period = std::chrono::seconds(10);  // 0: no periodic stats line
};

// vehicle (server 127.0.0.1:14540), offboard (server 127.0.0.1:14541), gcs (client 127.0.0.1:14550); the same
// as config/mavlink-router.yaml.
RouterConfig default_router_config();

// Reads `mavlink_router` from the document root; without that section, default_router_config().
RouterConfig read_router_config(const config::Node& root);

[[nodiscard]] const char* to_string(EndpointMode mode) noexcept;

}  // namespace vdt::mavlink_router
