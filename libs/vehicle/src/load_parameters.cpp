#include "vdt/vehicle/load_parameters.hpp"

#include <numbers>
#include <string>

namespace vdt::vehicle {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d vector3(const config::Node& node) {
  const auto v = node.as<std::vector<double>>();
  if (v.size() != 3) node.fail("expected a list of three numbers [x, y, z], got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

void read_mass(const config::Node& n, Kp2Parameters& p) {
  p.mass_kg = n.get_in("mass_kg", 0.1, 1000.0, p.mass_kg);
  if (auto inertia = n.find("inertia_kgm2")) {
    auto& i = p.inertia;
    i.ixx = inertia->get_in("ixx", 1e-6, 1e4, i.ixx);
    i.iyy = inertia->get_in("iyy", 1e-6, 1e4, i.iyy);
    i.izz = inertia->get_in("izz", 1e-6, 1e4, i.izz);
    i.ixy = inertia->get_in("ixy", -1e4, 1e4, i.ixy);
    i.ixz = inertia->get_in("ixz", -1e4, 1e4, i.ixz);
    i.iyz = inertia->get_in("iyz", -1e4, 1e4, i.iyz);
  }
  if (n.has("product_convention")) {
    const std::string c = n.get_choice("product_convention", {"integral", "tensor_element"});
    p.inertia.convention = c == "integral" ? dynamics::ProductConvention::kIntegral
                                           : dynamics::ProductConvention::kTensorElement;
  }
  if (auto cg = n.find("cg_offset_m")) p.cg_offset_m = vector3(*cg);
}

void read_aero(const config::Node& n, Kp2Parameters& p) {
  if (auto s = n.find("scale")) {
    auto& a = p.aero_scale;
    a.lift = s->get_in("CL", 0.1, 10.0, a.lift);
    a.drag = s->get_in("CD", 0.1, 10.0, a.drag);
    a.side_force = s->get_in("CY", 0.1, 10.0, a.side_force);
    a.roll = s->get_in("Cl", 0.1, 10.0, a.roll);
    a.pitch = s->get_in("Cm", 0.1, 10.0, a.pitch);
    a.yaw = s->get_in("Cn", 0.1, 10.0, a.yaw);
  }
}

void read_servo(const config::Node& n, propulsion::RateLimitedActuatorParams& s) {
  s.time_constant_s = n.get_in("time_constant_s", 1e-4, 10.0, s.time_constant_s);
  // A rate in deg/s is still an angle at the edge: converted here.
  if (n.has("rate_limit_deg_s")) s.rate_limit_rad_s = n.get_in("rate_limit_deg_s", 1e-3, 1e4) * kDeg;
  s.min_position_rad = n.get_degrees("min_deg", -90.0, 90.0, s.min_position_rad);
  s.max_position_rad = n.get_degrees("max_deg", -90.0, 90.0, s.max_position_rad);
}

void read_actuators(const config::Node& n, Kp2Parameters& p) {
  if (auto t = n.find("tilt")) {
    for (auto& a : p.propulsion.tilt_actuators) read_servo(*t, a);
  }
  if (auto a = n.find("aileron_servo")) read_servo(*a, p.surfaces.aileron_servo);
  if (auto r = n.find("ruddervator_servo")) read_servo(*r, p.surfaces.ruddervator_servo);
  if (n.has("ruddervator_rudder_sign")) {
    p.surfaces.ruddervator_rudder_sign =
        n.get_choice("ruddervator_rudder_sign", {"+1", "-1"}) == "+1" ? 1.0 : -1.0;
  }
  p.propulsion.motor.time_constant_s =
      n.get_in("motor_time_constant_s", 1e-4, 10.0, p.propulsion.motor.time_constant_s);
}

void read_propulsion(const config::Node& n, Kp2Parameters& p) {
  auto& m = p.propulsion.motor;
  m.reference_voltage_v = n.get_in("motor_reference_voltage_v", 1.0, 200.0, m.reference_voltage_v);
  auto& b = p.propulsion.battery;
  if (n.has("battery_cells_in_series")) b.cells_in_series = n.get<int>("battery_cells_in_series");
  if (n.has("battery_packs_in_parallel")) b.packs_in_parallel = n.get<int>("battery_packs_in_parallel");
  b.pack_capacity_ah = n.get_in("battery_pack_capacity_ah", 0.1, 1000.0, b.pack_capacity_ah);
  p.propulsion.auxiliary_power_w = n.get_in("auxiliary_power_w", 0.0, 1e4, p.propulsion.auxiliary_power_w);
  p.propulsion.propeller.rotor_inertia_kgm2 =
      n.get_in("rotor_inertia_kgm2", 1e-7, 1.0, p.propulsion.propeller.rotor_inertia_kgm2);
  if (auto rotors = n.find("rotor_positions_m")) {
    const auto e = rotors->elements();
    if (e.size() != p.propulsion.rotors.size())
      rotors->fail("expected four rotor positions (FR, RL, FL, RR)");
    for (std::size_t i = 0; i < e.size(); ++i) p.propulsion.rotors[i].position_m = vector3(e[i]);
  }
}

void read_gear(const config::Node& n, Kp2Parameters& p) {
  if (auto pts = n.find("points_m")) {
    p.gear.points_m.clear();
    for (const auto& e : pts->elements()) p.gear.points_m.push_back(vector3(e));
  }
  p.gear.static_deflection_m = n.get_in("static_deflection_m", 1e-4, 0.5, p.gear.static_deflection_m);
  p.gear.mu_static = n.get_in("mu_static", 0.01, 3.0, p.gear.mu_static);
  p.gear.mu_kinetic = n.get_in("mu_kinetic", 0.01, 3.0, p.gear.mu_kinetic);
}

}  // namespace

Kp2Parameters load_kp2_parameters(const config::Node& root) {
  Kp2Parameters p;
  if (auto meta = root.find("metadata")) meta->accept_any();
  if (auto n = root.find("mass")) read_mass(*n, p);
  if (auto n = root.find("aero")) read_aero(*n, p);
  if (auto n = root.find("actuators")) read_actuators(*n, p);
  if (auto n = root.find("propulsion")) read_propulsion(*n, p);
  if (auto n = root.find("gear")) read_gear(*n, p);
  p.validate();
  return p;
}

Kp2Parameters load_kp2_parameters_file(const std::filesystem::path& file) {
  const config::Document doc = config::Document::load_file(file);
  Kp2Parameters p = load_kp2_parameters(doc.root());
  doc.reject_unknown_keys();
  return p;
}

}  // namespace vdt::vehicle
