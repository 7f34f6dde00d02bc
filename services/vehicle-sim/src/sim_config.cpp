#include "sim_config.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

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
  // PX4 takes SETUP_SIGNING (and unsigned frames) on USB only; here the GCS link can stand for that cable.
  c.signing_trusted_gcs = n.get_choice("trusted_link", {"none", "gcs"}, "none") == "gcs";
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
    if (i->has("position_ned_m")) c.initial_position_ned = vector3(*i, "position_ned_m", 5000.0);
  }
  c.noise.validate();
  return c;
}

namespace {

InstancesConfig read_instances(const config::Node& n) {
  InstancesConfig c;
  c.count = static_cast<int>(n.get_in("count", 1, 250, c.count));
  c.sysid_step = static_cast<int>(n.get_in("sysid_step", 0, 254, c.sysid_step));
  c.port_step = static_cast<int>(n.get_in("port_step", 1, 1000, c.port_step));
  c.shared_link = n.get<bool>("shared_link", c.shared_link);
  if (n.has("spawn_step_ned_m")) c.spawn_step_ned = vector3(n, "spawn_step_ned_m", 1000.0);
  return c;
}

InstanceOverride read_override(const config::Node& e, const VehicleSimConfig& base) {
  InstanceOverride o;
  o.instance = static_cast<int>(e.get_in("instance", 0, 249));
  if (auto p = e.find("px4")) {
    o.px4 = px4sim::load_px4_params(*p, base.px4);
    o.sysid_given = p->has("MAV_SYS_ID");
  }
  if (auto s = e.find("signing")) {
    VehicleSimConfig tmp;
    read_signing(*s, tmp);
    o.signing_off = !tmp.signing_key_file;
    o.signing_key_file = tmp.signing_key_file;
    o.signing_required = tmp.signing_required;
    o.signing_link_id = tmp.signing_link_id;
  }
  if (auto i = e.find("initial")) {
    if (i->has("position_ned_m")) o.initial_position_ned = vector3(*i, "position_ned_m", 5000.0);
  }
  return o;
}

}  // namespace

FleetConfig read_fleet_config(const config::Node& root) {
  FleetConfig f;
  f.base = read_vehicle_sim_config(root);
  const auto top = root.find("vehicle_sim");
  if (!top) return f;
  if (auto i = top->find("instances")) f.instances = read_instances(*i);
  if (auto v = top->find("vehicles")) {
    for (const auto& e : v->elements()) {
      InstanceOverride o = read_override(e, f.base);
      for (const auto& earlier : f.overrides)
        if (earlier.instance == o.instance) e.child("instance").fail("instance " + std::to_string(o.instance) + " is listed twice");
      f.overrides.push_back(std::move(o));
    }
  }
  try {
    validate_instances(f);
  } catch (const std::invalid_argument& why) {
    (top->has("instances") ? top->child("instances") : *top).fail(why.what());
  }
  return f;
}

VehicleSimConfig instance_config(const FleetConfig& fleet, int i) {
  if (i < 0 || i >= fleet.instances.count) throw std::invalid_argument("instance " + std::to_string(i) + " out of range");
  const InstancesConfig& in = fleet.instances;
  VehicleSimConfig c = fleet.base;
  auto offset_port = [&](std::uint16_t base, const char* which) -> std::uint16_t {
    if (base == 0 || in.shared_link) return base;  // any free port each, or the one shared port
    const long p = static_cast<long>(base) + static_cast<long>(i) * in.port_step;
    if (p > 65535)
      throw std::invalid_argument(std::string("instance ") + std::to_string(i) + "'s " + which + " port " +
                                  std::to_string(p) + " is past 65535 (lower the count or the base port)");
    return static_cast<std::uint16_t>(p);
  };
  c.bind.port = offset_port(c.bind.port, "offboard");
  if (c.gcs_bind) c.gcs_bind->port = offset_port(c.gcs_bind->port, "gcs");
  const InstanceOverride* o = nullptr;
  for (const auto& x : fleet.overrides)
    if (x.instance == i) o = &x;
  if (o && o->px4) c.px4 = *o->px4;
  if (!(o && o->sysid_given)) {
    const int sysid = static_cast<int>(fleet.base.px4.sysid) + i * in.sysid_step;
    if (sysid > 255)
      throw std::invalid_argument("instance " + std::to_string(i) + "'s MAV_SYS_ID " + std::to_string(sysid) +
                                  " is past 255 (lower the count, sysid_step or MAV_SYS_ID)");
    c.px4.sysid = static_cast<std::uint8_t>(sysid);
  }
  c.initial_position_ned = fleet.base.initial_position_ned + static_cast<double>(i) * in.spawn_step_ned;
  c.noise.seed = fleet.base.noise.seed + static_cast<std::uint32_t>(i);  // independent sensors per aircraft
  if (c.wind.turbulence) c.wind.turbulence->seed += static_cast<std::uint32_t>(i);
  if (o) {
    if (o->initial_position_ned) c.initial_position_ned = *o->initial_position_ned;
    if (o->signing_off) {
      c.signing_key_file.reset();
      c.signing_required = false;
    } else if (o->signing_key_file) {
      c.signing_key_file = o->signing_key_file;
      c.signing_required = *o->signing_required;
      c.signing_link_id = *o->signing_link_id;
    }
  }
  return c;
}

void validate_instances(const FleetConfig& fleet) {
  std::vector<int> sysids;
  for (int i = 0; i < fleet.instances.count; ++i) {
    const int id = instance_config(fleet, i).px4.sysid;
    for (std::size_t k = 0; k < sysids.size(); ++k)
      if (sysids[k] == id)
        throw std::invalid_argument("instances " + std::to_string(k) + " and " + std::to_string(i) +
                                    " would both be MAV_SYS_ID " + std::to_string(id));
    sysids.push_back(id);
  }
}

}  // namespace vdt::vehicle_sim
