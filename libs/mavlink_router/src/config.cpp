#include "vdt/mavlink_router/config.hpp"

#include <algorithm>
#include <set>

namespace vdt::mavlink_router {
namespace {

constexpr long kMaxMsgId = 0xFFFFFF;

// Unknown keys are refused where they stand, so the error carries their own line rather than a summary.
void only_keys(const config::Node& node, const std::vector<std::string>& allowed) {
  for (const auto& k : node.keys()) {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) {
        list += (list.empty() ? "" : ", ") + a;
      }
      node.child(k).fail("unknown key; expected one of: " + list);
    }
  }
}

std::vector<std::uint32_t> read_ids(const config::Node& list) {
  std::vector<std::uint32_t> ids;
  for (const auto& e : list.elements()) {
    const long v = e.as<long>();
    if (v < 0 || v > kMaxMsgId) {
      e.fail("message id " + std::to_string(v) + " is outside 0..16777215");
    }
    ids.push_back(static_cast<std::uint32_t>(v));
  }
  return ids;
}

bool valid_name(const std::string& name) {
  return !name.empty() && name.size() <= 32 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

EndpointConfig read_endpoint(const config::Node& e) {
  only_keys(e, {"name", "mode", "address", "port", "allow_remote", "allow_msg_ids", "block_msg_ids",
                "peer_timeout_s"});
  EndpointConfig c;
  c.name = e.get<std::string>("name");
  if (!valid_name(c.name)) {
    e.child("name").fail("'" + c.name + "' is not a name of 1..32 letters, digits, '_' or '-'");
  }
  c.mode =
      e.get_choice("mode", {"server", "client"}) == "server" ? EndpointMode::server : EndpointMode::client;
  c.allow_remote = e.get<bool>("allow_remote", false);

  const auto port_node = e.child("port");
  const long port = port_node.as<long>();
  const long min_port = c.mode == EndpointMode::server ? 0 : 1;  // a server may ask for any free port
  if (port < min_port || port > 65535) {
    port_node.fail("port " + std::to_string(port) + " is outside " + std::to_string(min_port) + "..65535");
  }
  const auto address_node = e.child("address");
  const auto text = address_node.as<std::string>();
  const auto address = parse_ipv4(text, static_cast<std::uint16_t>(port));
  if (!address) {
    address_node.fail("'" + text + "' is not an IPv4 address (dotted quad, no host names)");
  }
  if (!address->is_loopback() && !c.allow_remote) {
    address_node.fail("'" + text +
                      "' is outside 127.0.0.0/8; set allow_remote: true on this endpoint to use it");
  }
  if (c.mode == EndpointMode::client && address->ip == 0) {
    address_node.fail("a client endpoint needs a destination address, not 0.0.0.0");
  }
  c.address = *address;

  const bool has_allow = e.has("allow_msg_ids");
  if (has_allow && e.has("block_msg_ids")) {
    e.child("block_msg_ids").fail("give allow_msg_ids or block_msg_ids, not both");
  }
  if (has_allow) {
    c.filter = MsgIdFilter::allow(read_ids(e.child("allow_msg_ids")));
  } else if (e.has("block_msg_ids")) {
    c.filter = MsgIdFilter::block(read_ids(e.child("block_msg_ids")));
  }
  if (e.has("peer_timeout_s")) {
    if (c.mode != EndpointMode::server) {
      e.child("peer_timeout_s").fail("only a server endpoint locks onto a peer");
    }
    c.peer_timeout = seconds(e.get_in("peer_timeout_s", 0.01, 3600.0));
  }
  return c;
}

}  // namespace

RouterConfig default_router_config() {
  RouterConfig c;
  EndpointConfig vehicle;
  vehicle.name = "vehicle";
  vehicle.mode = EndpointMode::server;
  vehicle.address = loopback(14540);
  EndpointConfig offboard;
  offboard.name = "offboard";
  offboard.mode = EndpointMode::server;
  offboard.address = loopback(14541);
  EndpointConfig gcs;
  gcs.name = "gcs";
  gcs.mode = EndpointMode::client;
  gcs.address = loopback(14550);
  c.endpoints = {vehicle, offboard, gcs};
  return c;
}

RouterConfig read_router_config(const config::Node& root) {
  const auto section = root.find("mavlink_router");
  if (!section) {
    return default_router_config();
  }
  only_keys(*section, {"endpoints", "stats_period_s"});
  RouterConfig c;
  c.stats_period = seconds(section->get_in("stats_period_s", 0.0, 86400.0, 10.0));
  const auto list = section->child("endpoints");
  const auto elements = list.elements();
  if (elements.empty()) {
    list.fail("list at least two endpoints: a router with fewer has nowhere to send");
  }
  if (elements.size() > kMaxEndpointsInConfig) {
    list.fail("at most " + std::to_string(kMaxEndpointsInConfig) + " endpoints are supported");
  }
  std::set<std::string> names;
  std::set<Ipv4Address> binds;
  for (const auto& e : elements) {
    EndpointConfig ep = read_endpoint(e);
    if (!names.insert(ep.name).second) {
      e.child("name").fail("endpoint name '" + ep.name + "' is used twice");
    }
    if (ep.mode == EndpointMode::server && ep.address.port != 0 && !binds.insert(ep.address).second) {
      e.child("port").fail("another server endpoint already binds " + to_string(ep.address));
    }
    c.endpoints.push_back(std::move(ep));
  }
  if (c.endpoints.size() < 2) {
    list.fail("list at least two endpoints: a router with fewer has nowhere to send");
  }
  return c;
}

const char* to_string(EndpointMode mode) noexcept {
  return mode == EndpointMode::server ? "server" : "client";
}

}  // namespace vdt::mavlink_router
