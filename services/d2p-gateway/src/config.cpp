#include "vdt/d2p_gateway/config.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace vdt::d2p_gateway {
namespace {

std::chrono::nanoseconds seconds_in(const config::Node& n, std::string_view key, double lo, double hi,
                                    std::chrono::nanoseconds fallback) {
  const double s = n.get_in(key, lo, hi, static_cast<double>(fallback.count()) * 1e-9);
  return std::chrono::nanoseconds(static_cast<std::int64_t>(std::llround(s * 1e9)));
}

std::uint8_t mavlink_id(const config::Node& n, std::string_view key, std::uint8_t fallback) {
  return static_cast<std::uint8_t>(n.get_in(key, 1, 255, fallback));
}

d2p::FirmwareLimits read_limits(const config::Node& n, d2p::FirmwareLimits l) {
  l.max_horizontal_speed_mps = n.get_in("max_horizontal_speed_mps", 0.1, 50.0, l.max_horizontal_speed_mps);
  l.max_up_speed_mps = n.get_in("max_up_speed_mps", 0.1, 20.0, l.max_up_speed_mps);
  l.max_down_speed_mps = n.get_in("max_down_speed_mps", 0.1, 20.0, l.max_down_speed_mps);
  l.max_horizontal_lead_m = n.get_in("max_horizontal_lead_m", 0.1, 100.0, l.max_horizontal_lead_m);
  l.max_up_lead_m = n.get_in("max_up_lead_m", 0.1, 100.0, l.max_up_lead_m);
  l.max_down_lead_m = n.get_in("max_down_lead_m", 0.1, 100.0, l.max_down_lead_m);
  return l;
}

d2p::LeadConfig read_lead(const config::Node& n, d2p::LeadConfig l) {
  const std::string mode = n.get_choice("mode", {"off", "fixed", "adaptive"}, d2p::to_string(l.mode));
  l.mode = mode == "fixed" ? d2p::LeadMode::fixed : mode == "adaptive" ? d2p::LeadMode::adaptive : d2p::LeadMode::off;
  l.max_lead_s = n.get_in("max_lead_s", 0.01, 2.0, l.max_lead_s);
  l.lead_s = n.get_in("lead_s", 0.0, l.max_lead_s, std::min(l.lead_s, l.max_lead_s));
  l.window_s = n.get_in("window_s", 1.0, 60.0, l.window_s);
  l.min_excitation_mps = n.get_in("min_excitation_mps", 0.01, 20.0, l.min_excitation_mps);
  l.max_acceleration_mps2 = n.get_in("max_acceleration_mps2", 0.0, 50.0, l.max_acceleration_mps2);
  l.estimate_period_s = n.get_in("estimate_period_s", 0.1, 60.0, l.estimate_period_s);
  return l;
}

VehicleEndpoint read_vehicle(const config::Node& n, bool allow_remote) {
  VehicleEndpoint v;
  v.vehicle_id = n.get<std::string>("vehicle_id");
  if (v.vehicle_id.empty() || v.vehicle_id.size() > 32) n.child("vehicle_id").fail("1..32 characters (the bus key)");
  const auto a = n.child("aircraft");
  const std::string address = a.get<std::string>("address", "127.0.0.1");
  const auto port = static_cast<std::uint16_t>(a.get_in("port", 1, 65535, 14580));
  auto ip = mavlink_router::parse_ipv4(address, port);
  if (!ip) a.child("address").fail("not a dotted IPv4 address: " + address);
  if (!ip->is_loopback() && !allow_remote) {
    a.child("address").fail(address + " is not a loopback address; set allow_remote: true to reach other hosts");
  }
  v.aircraft = *ip;
  v.aircraft_system = mavlink_id(a, "sysid", 1);
  v.aircraft_component = mavlink_id(a, "compid", 1);
  return v;
}

}  // namespace

d2p::BridgeConfig GatewayConfig::bridge_for(const VehicleEndpoint& v) const {
  d2p::BridgeConfig b = bridge;
  b.vehicle_id = v.vehicle_id;
  b.aircraft_system = v.aircraft_system;
  b.aircraft_component = v.aircraft_component;
  return b;
}

GatewayConfig read_config(const config::Node& root) {
  GatewayConfig c;
  const auto section = root.find("d2p_gateway");
  if (!section) {
    c.vehicles.push_back({"kp2-1", mavlink_router::loopback(14580), 1, 1});
    return c;
  }
  const config::Node& s = *section;
  c.allow_remote = s.get<bool>("allow_remote", false);
  if (auto vs = s.find("vehicles")) {
    std::set<std::string> ids;
    for (const auto& v : vs->elements()) {
      c.vehicles.push_back(read_vehicle(v, c.allow_remote));
      if (!ids.insert(c.vehicles.back().vehicle_id).second) v.child("vehicle_id").fail("duplicate vehicle_id");
      if (auto sig = v.find("signing")) c.vehicle_key_files[c.vehicles.back().vehicle_id] = sig->get_path("key_file");
    }
    if (c.vehicles.empty()) vs->fail("list at least one vehicle");
  } else {
    c.vehicles.push_back({"kp2-1", mavlink_router::loopback(14580), 1, 1});
  }
  auto& b = c.bridge;
  if (auto g = s.find("gateway")) {
    b.own_system = mavlink_id(*g, "sysid", b.own_system);
    b.own_component = mavlink_id(*g, "compid", b.own_component);
  }
  b.stream_rate_hz = s.get_in("stream_rate_hz", 2.0, 200.0, b.stream_rate_hz);
  b.setpoint_trigger = s.get_choice("setpoint_trigger", {"twin_arrival", "timer"}, d2p::to_string(b.setpoint_trigger)) == "timer"
                           ? d2p::SetpointTrigger::timer
                           : d2p::SetpointTrigger::twin_arrival;
  b.twin_arrival_grace = s.get_in("twin_arrival_grace", 0.05, 0.45, b.twin_arrival_grace);
  const std::string mask = s.get_choice("type_mask", {"position_velocity_yaw", "velocity_yaw", "position_yaw"},
                                        "position_velocity_yaw");
  b.type_mask = mask == "velocity_yaw"   ? d2p::masks::velocity_yaw
                : mask == "position_yaw" ? d2p::masks::position_yaw
                                         : d2p::masks::position_velocity_yaw;
  if (auto l = s.find("firmware_limits")) b.limits = read_limits(*l, b.limits);
  b.stale_threshold = seconds_in(s, "stale_threshold_s", 0.01, 5.0, b.stale_threshold);
  b.telemetry_timeout = seconds_in(s, "telemetry_timeout_s", 0.1, 30.0, b.telemetry_timeout);
  b.pre_stream = seconds_in(s, "pre_stream_s", 0.5, 10.0, b.pre_stream);
  b.confirm_timeout = seconds_in(s, "confirm_timeout_s", 0.1, 30.0, b.confirm_timeout);
  b.engagement_loss_grace = seconds_in(s, "engagement_loss_grace_s", 0.1, 30.0, b.engagement_loss_grace);
  b.commands.retry_interval = seconds_in(s, "command_retry_s", 0.05, 10.0, b.commands.retry_interval);
  b.commands.max_attempts = static_cast<int>(s.get_in("command_attempts", 1, 256, b.commands.max_attempts));
  b.auto_engage = s.get<bool>("auto_engage", false);
  b.require_twin_health = s.get<bool>("require_twin_health", true);
  b.land_with_twin = s.get<bool>("land_with_twin", b.land_with_twin);
  if (auto l = s.find("lead")) b.lead = read_lead(*l, b.lead);
  c.disengage_action = s.get_choice("disengage_action", {"hold", "land"}, "hold") == "land" ? d2p::DisengageAction::land
                                                                                             : d2p::DisengageAction::hold;
  c.twin_service = s.get<std::string>("twin_service", c.twin_service);
  c.link_status_rate_hz = s.get_in("link_status_rate_hz", 0.1, 50.0, c.link_status_rate_hz);
  c.realtime_priority = static_cast<int>(s.get_in("realtime_priority", 0, 99, 0));
  if (auto sig = s.find("signing")) c.signing_key_file = sig->get_path("key_file");
  for (const auto& v : c.vehicles) {
    try {
      c.bridge_for(v).validate();
    } catch (const d2p::D2pError& e) {
      s.fail(e.what());
    }
  }
  return c;
}

}  // namespace vdt::d2p_gateway
