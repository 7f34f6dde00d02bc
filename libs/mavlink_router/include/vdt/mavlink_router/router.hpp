#pragma once

// The routing decision, free of sockets so it can be tested frame by frame. Rules (docs/MAVLINK_ROUTER.md):
// - a CRC-checked frame teaches the table that its source (sysid, compid) lives behind the endpoint it came
//   in on; an unchecked frame (unknown id) is forwarded but teaches nothing, since it may be garbage;
// - no target field, or target_system 0: to every endpoint;
// - target_system known: only to the endpoints where (target_system, target_component) was heard, or where
//   target_system was heard when the component is 0 or not yet seen;
// - target_system never heard: to every endpoint, so that a command can reach a system before its first
//   heartbeat;
// - never back to the source endpoint, nor to another endpoint where the frame's own source was heard (a
//   loop between two links would otherwise echo it forever).

#include <cstddef>
#include <cstdint>
#include <string>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink_router/routing_table.hpp"

namespace vdt::mavlink_router {

struct RouteStats {
  std::uint64_t frames = 0;
  std::uint64_t broadcast = 0;     // no target field, or target_system 0
  std::uint64_t targeted = 0;      // target_system known: sent to its endpoints only
  std::uint64_t flooded = 0;       // target_system not (yet) known: sent everywhere
  std::uint64_t unroutable = 0;    // no endpoint left (e.g. target only behind the source)
  std::uint64_t loop_blocked = 0;  // an endpoint skipped because the frame's source lives there too
  std::uint64_t unchecked = 0;     // unknown id, forwarded without learning
};

std::string to_string(const RouteStats& stats);

class Router {
 public:
  // Throws RouterError unless 1 <= endpoint_count <= kMaxEndpoints.
  explicit Router(std::size_t endpoint_count);

  // Learns the frame's source and returns the endpoints it goes to.
  EndpointMask route(std::size_t source, const mavlink::Frame& frame) noexcept;

  void forget_endpoint(std::size_t endpoint) noexcept { table_.forget_endpoint(endpoint); }
  [[nodiscard]] const RoutingTable& table() const noexcept { return table_; }
  [[nodiscard]] const RouteStats& stats() const noexcept { return stats_; }
  [[nodiscard]] std::size_t endpoint_count() const noexcept { return count_; }

 private:
  std::size_t count_;
  EndpointMask all_;
  RoutingTable table_;
  RouteStats stats_;
};

}  // namespace vdt::mavlink_router
