#include "sim_config.hpp"

#include <numbers>

namespace vdt::vehicle_sim {

namespace {

Eigen::Vector3d vector3(const config::Node& n, std::string_view key, double limit) {
  const auto v = n.get<std::vector<double>>(key);
  if (v.size() != 3) n.child(key).fail("needs three numbers [north, east, down]");
  for (double x : v) {
    if (!std::isfinite(x) || std::abs(x) > limit) n.child(key).fail("components must lie within +-" + std::to_string(limit));
  }
  return {v[0], v[1], v[2]};
}

// `address` and `port` of a link: loopback only.
mavlink_router::Ipv4Address link_address(const config::Node& n, std::uint16_t default_port) {
  const std::string address = n.get<std::string>("address", "127.0.0.1");
  const int port = static_cast<int>(n.get_in("port", 0, 65535, default_port));
  const auto parsed = mavlink_router::parse_ipv4(address, static_cast<std::uint16_t>(port));
  if (!parsed) n.child("address").fail("'" + address + "' is not a dotted-quad IPv4 address");
  if (!parsed->is_loopback()) n.child("address").fail("only 127.0.0.0/8 is allowed (a simulator is a local program)");
  return *parsed;
}

void read_link(const config::Node& n, VehicleSimConfig& c) {
  c.bind = link_address(n, c.bind.port);
  c.peer_timeout_s = n.get_in("peer_timeout_s", 0.01, 3600.0, c.peer_timeout_s);
}

void read_gcs_link(const config::Node& n, VehicleSimConfig& c) {
  const bool enabled = n.get<bool>("enabled", false);
  const mavlink_router::Ipv4Address a = link_address(n, 18570);
  if (a.port == c.bind.port && a.port != 0 && enabled) n.child("port").fail("the offboard link uses this port");
  if (enabled) c.gcs_bind = a;
}

void read_signing(const config::Node& n, VehicleSimConfig& c) {
  const std::string mode = n.get_choice("mode", {"off", "optional", "required"}, "off");
  if (mode == "off") {
    if (n.has("key_file")) n.child("key_file").fail("a key without signing: set mode to optional or required");
    return;
  }
  c.signing_key_file = n.get_path("key_file");
  c.signing_required = mode == "required";
  c.signing_link_id = static_cast<std::uint8_t>(n.get_in("link_id", 0, 255, 0));
}

void read_noise(const config::Node& n, VehicleSimConfig& c) {
  auto& s = c.noise;
  s.position_m = n.get_in("position_m", 0.0, 10.0, s.position_m);
  s.velocity_mps = n.get_in("velocity_mps", 0.0, 5.0, s.velocity_mps);
  s.attitude_rad = n.get_degrees("attitude_deg", 0.0, 10.0, s.attitude_rad);
  s.body_rate_rad_s = n.get_degrees("body_rate_deg_s", 0.0, 30.0, s.body_rate_rad_s);
  s.airspeed_mps = n.get_in("airspeed_mps", 0.0, 5.0, s.airspeed_mps);
  s.battery_voltage_v = n.get_in("battery_voltage_v", 0.0, 2.0, s.battery_voltage_v);
  s.seed = static_cast<std::uint32_t>(n.get_in("seed", 0, 4294967295.0, s.seed));
}

void read_wind(const config::Node& n, VehicleSimConfig& c) {
  if (n.has("steady_ned_mps")) c.wind.steady_ned = vector3(n, "steady_ned_mps", 30.0);
  if (auto t = n.find("turbulence")) {
    if (t->get<bool>("enabled", true)) {
      dynamics::DrydenOptions d;
      d.wind_speed_20ft = t->get_in("wind_speed_20ft_mps", 0.0, 25.0, d.wind_speed_20ft);
      d.wingspan = t->get_in("wingspan_m", 0.0, 10.0, 0.0);
      d.seed = static_cast<std::uint32_t>(t->get_in("seed", 0, 4294967295.0, d.seed));
      c.wind.turbulence = d;
    }
  }
}

}  // namespace

VehicleSimConfig read_vehicle_sim_config(const config::Node& root) {
  VehicleSimConfig c;
  const auto top = root.find("vehicle_sim");
  if (!top) return c;
  const config::Node& n = *top;
  if (auto l = n.find("link")) read_link(*l, c);
  if (auto g = n.find("gcs_link")) read_gcs_link(*g, c);
  if (auto p = n.find("px4")) c.px4 = px4sim::load_px4_params(*p);
  if (auto h = n.find("home")) {
    c.px4.home_lat_rad = h->get_degrees("lat_deg", -90.0, 90.0, c.px4.home_lat_rad);
    c.px4.home_lon_rad = h->get_degrees("lon_deg", -180.0, 180.0, c.px4.home_lon_rad);
    c.px4.home_alt_m = h->get_in("alt_m", -500.0, 9000.0, c.px4.home_alt_m);
  }
  if (n.has("vehicle_file")) c.vehicle_file = n.get_path("vehicle_file");
  if (n.has("gains_file")) c.gains_file = n.get_path("gains_file");
  if (auto s = n.find("signing")) read_signing(*s, c);
  if (auto l = n.find("loop")) {
    c.physics_rate_hz = l->get_in("physics_rate_hz", 50.0, 2000.0, c.physics_rate_hz);
    c.speed = l->get_in("speed", 0.1, 50.0, c.speed);
  }
  if (auto a = n.find("actuators")) c.actuator_delay_s = a->get_in("delay_s", 0.0, 0.5, c.actuator_delay_s);
  if (auto t = n.find("telemetry")) {
    c.telemetry_latency_s = t->get_in("latency_s", 0.0, 1.0, c.telemetry_latency_s);
    if (auto nz = t->find("noise")) read_noise(*nz, c);
  }
  if (auto w = n.find("wind")) read_wind(*w, c);
  if (auto i = n.find("initial")) {
    c.initial_soc = i->get_in("state_of_charge", 0.05, 1.0, c.initial_soc);
    c.initial_heading_rad = i->get_degrees("heading_deg", -180.0, 360.0, c.initial_heading_rad);
  }
  c.noise.validate();
  return c;
}

}  // namespace vdt::vehicle_sim
