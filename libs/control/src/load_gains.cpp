#include <optional>
#include <string>

#include "vdt/control/errors.hpp"
#include "vdt/control/gains.hpp"

namespace vdt::control {

namespace {

using config::Node;

// Each reader takes the optional section and overwrites only what the file lists.
void num(const std::optional<Node>& n, const char* key, double& v, double lo, double hi) {
  if (n) v = n->get_in(key, lo, hi, v);
}
void deg(const std::optional<Node>& n, const char* key, double& v, double lo_deg, double hi_deg) {
  if (n) v = n->get_degrees(key, lo_deg, hi_deg, v);
}
std::optional<Node> sub(const std::optional<Node>& n, const char* key) {
  return n ? n->find(key) : std::nullopt;
}

void read_axis(const std::optional<Node>& n, AxisGains& g) {
  num(n, "p", g.p, 0.0, 50.0);
  num(n, "i", g.i, 0.0, 50.0);
  num(n, "d", g.d, 0.0, 5.0);
  num(n, "ff", g.ff, 0.0, 50.0);
  num(n, "integral_limit", g.integral_limit, 0.0, 1.0);
}

void read_rate(const std::optional<Node>& n, RateControlParams& r) {
  read_axis(sub(n, "roll"), r.roll);
  read_axis(sub(n, "pitch"), r.pitch);
  read_axis(sub(n, "yaw"), r.yaw);
  num(n, "derivative_cutoff_hz", r.derivative_cutoff_hz, 0.0, 500.0);
  if (n && n->has("torque_scale_nm")) {
    const Node t = n->child("torque_scale_nm");
    const auto v = t.as<std::vector<double>>();
    if (v.size() != 3) t.fail("needs three values (roll, pitch, yaw)");
    for (int k = 0; k < 3; ++k) {
      if (!(v[static_cast<std::size_t>(k)] > 0.0)) t.fail("values must be > 0");
      r.torque_scale_nm[k] = v[static_cast<std::size_t>(k)];
    }
  }
}

}  // namespace

void WingLiftParams::validate() const {
  require_in("lift.cl0", cl0, -2.0, 2.0);
  require_in("lift.cl_alpha", cl_alpha, 0.0, 10.0);
  require_in("lift.cl_max", cl_max, 0.0, 3.0);
  require_in("lift.min_airspeed_mps", min_airspeed_mps, 0.0, 30.0);
}

void ModeParams::validate() const {
  require_in("modes.takeoff_speed_mps", takeoff_speed_mps, 0.1, 10.0);
  require_in("modes.takeoff_done_m", takeoff_done_m, 0.01, 10.0);
  require_in("modes.land_speed_mps", land_speed_mps, 0.1, 5.0);
  require_in("modes.waypoint_acceptance_m", waypoint_acceptance_m, 0.05, 100.0);
  require_in("modes.default_speed_mps", default_speed_mps, 0.1, 50.0);
  require_in("modes.yaw_rate_max_deg_s", yaw_rate_max, 0.0, 10.0);
  require_in("modes.hold_lock_speed_mps", hold_lock_speed_mps, 0.01, 10.0);
  land_detector.validate();
}

void ControlGains::validate() const {
  mc.position.validate();
  mc.velocity.validate();
  mc.thrust.validate();
  mc.attitude.validate();
  mc.rate.validate("multicopter.rate");
  fw.tecs.validate();
  fw.l1.validate();
  fw.attitude.validate();
  fw.navigation.validate();
  fw.rate.validate("fixed_wing.rate");
  vtol.validate();
  allocation.validate();
  lift.validate();
  modes.validate();
}

ControlGains load_control_gains(const Node& root) {
  ControlGains g;
  const std::optional<Node> r = root;
  const auto mc = sub(r, "multicopter");
  {
    const auto n = sub(mc, "position");
    auto& p = g.mc.position;
    num(n, "xy_p", p.xy_p, 0.0, 20.0);
    num(n, "z_p", p.z_p, 0.0, 20.0);
    num(n, "xy_vel_max_mps", p.xy_vel_max, 0.1, 50.0);
    num(n, "z_vel_max_up_mps", p.z_vel_max_up, 0.1, 20.0);
    num(n, "z_vel_max_down_mps", p.z_vel_max_down, 0.1, 20.0);
    num(n, "acc_hor_max_mps2", p.acc_hor_max, 0.1, 50.0);
    num(n, "acc_up_max_mps2", p.acc_up_max, 0.1, 50.0);
    num(n, "acc_down_max_mps2", p.acc_down_max, 0.1, 50.0);
  }
  {
    const auto n = sub(mc, "velocity");
    auto& p = g.mc.velocity;
    num(n, "xy_p", p.xy_p, 0.0, 20.0);
    num(n, "xy_i", p.xy_i, 0.0, 20.0);
    num(n, "xy_d", p.xy_d, 0.0, 5.0);
    num(n, "z_p", p.z_p, 0.0, 30.0);
    num(n, "z_i", p.z_i, 0.0, 30.0);
    num(n, "z_d", p.z_d, 0.0, 5.0);
    num(n, "derivative_cutoff_hz", p.derivative_cutoff_hz, 0.0, 100.0);
    num(n, "integral_max_mps2", p.integral_max_mps2, 0.0, 20.0);
  }
  {
    const auto n = sub(mc, "thrust");
    auto& p = g.mc.thrust;
    num(n, "hover_thrust", p.hover_thrust, 0.05, 0.9);
    num(n, "thrust_min", p.thrust_min, 0.0, 1.0);
    num(n, "thrust_max", p.thrust_max, 0.0, 1.0);
    deg(n, "tilt_max_deg", p.tilt_max_rad, 0.0, 85.0);
    num(n, "xy_thrust_margin", p.xy_thrust_margin, 0.0, 0.5);
  }
  {
    const auto n = sub(mc, "attitude");
    auto& p = g.mc.attitude;
    num(n, "roll_p", p.roll_p, 0.0, 30.0);
    num(n, "pitch_p", p.pitch_p, 0.0, 30.0);
    num(n, "yaw_p", p.yaw_p, 0.0, 30.0);
    num(n, "yaw_weight", p.yaw_weight, 0.0, 1.0);
    deg(n, "roll_rate_max_deg_s", p.roll_rate_max, 0.0, 1000.0);
    deg(n, "pitch_rate_max_deg_s", p.pitch_rate_max, 0.0, 1000.0);
    deg(n, "yaw_rate_max_deg_s", p.yaw_rate_max, 0.0, 1000.0);
  }
  read_rate(sub(mc, "rate"), g.mc.rate);

  const auto fw = sub(r, "fixed_wing");
  {
    const auto n = sub(fw, "tecs");
    auto& p = g.fw.tecs;
    num(n, "airspeed_trim_mps", p.airspeed_trim_mps, 1.0, 100.0);
    num(n, "airspeed_min_mps", p.airspeed_min_mps, 1.0, 100.0);
    num(n, "airspeed_max_mps", p.airspeed_max_mps, 1.0, 100.0);
    num(n, "altitude_gain", p.altitude_gain, 0.0, 5.0);
    num(n, "airspeed_gain", p.airspeed_gain, 0.0, 5.0);
    num(n, "climb_max_mps", p.climb_max_mps, 0.0, 20.0);
    num(n, "sink_max_mps", p.sink_max_mps, 0.0, 20.0);
    num(n, "acceleration_max_mps2", p.acceleration_max_mps2, 0.0, 20.0);
    num(n, "thrust_trim_n", p.thrust_trim_n, 0.0, 1000.0);
    num(n, "thrust_max_n", p.thrust_max_n, 0.0, 1000.0);
    num(n, "thrust_damping", p.thrust_damping, 0.0, 20.0);
    num(n, "thrust_integral", p.thrust_integral, 0.0, 20.0);
    deg(n, "pitch_trim_deg", p.pitch_trim_rad, -30.0, 30.0);
    num(n, "speed_weight", p.speed_weight, 0.0, 2.0);
    num(n, "pitch_damping", p.pitch_damping, 0.0, 20.0);
    num(n, "pitch_integral", p.pitch_integral, 0.0, 20.0);
    deg(n, "pitch_min_deg", p.pitch_min_rad, -60.0, 0.0);
    deg(n, "pitch_max_deg", p.pitch_max_rad, 0.0, 60.0);
    num(n, "mass_kg", p.mass_kg, 0.1, 1000.0);
  }
  {
    const auto n = sub(fw, "l1");
    num(n, "period_s", g.fw.l1.period_s, 1.0, 100.0);
    num(n, "damping", g.fw.l1.damping, 0.1, 2.0);
    deg(n, "roll_max_deg", g.fw.l1.roll_max_rad, 0.0, 70.0);
  }
  {
    const auto n = sub(fw, "attitude");
    auto& p = g.fw.attitude;
    num(n, "roll_time_constant_s", p.roll_time_constant_s, 0.05, 5.0);
    num(n, "pitch_time_constant_s", p.pitch_time_constant_s, 0.05, 5.0);
    deg(n, "roll_rate_max_deg_s", p.roll_rate_max, 0.0, 1000.0);
    deg(n, "pitch_rate_max_deg_s", p.pitch_rate_max, 0.0, 1000.0);
    deg(n, "yaw_rate_max_deg_s", p.yaw_rate_max, 0.0, 1000.0);
  }
  read_rate(sub(fw, "rate"), g.fw.rate);
  {
    const auto n = sub(fw, "navigation");
    auto& p = g.fw.navigation;
    num(n, "loiter_radius_m", p.loiter_radius_m, 10.0, 5000.0);
    if (n && n->has("loiter_direction")) {
      const std::string d = n->get_choice("loiter_direction", {"clockwise", "counter-clockwise"});
      p.loiter_direction =
          d == "clockwise" ? LoiterDirection::kClockwise : LoiterDirection::kCounterClockwise;
    }
    num(n, "velocity_deadband_mps", p.velocity_deadband_mps, 0.0, 10.0);
    num(n, "target_change_m", p.target_change_m, 0.01, 1000.0);
    deg(n, "course_lock_deg", p.course_lock_rad, 0.0, 45.0);
  }

  {
    const auto n = sub(r, "vtol");
    auto& p = g.vtol;
    num(n, "tilt_mc", p.tilt_mc, 0.0, 1.0);
    num(n, "tilt_trans", p.tilt_trans, 0.0, 1.0);
    num(n, "tilt_fw", p.tilt_fw, 0.0, 1.0);
    num(n, "f_trans_dur_s", p.f_trans_dur_s, 0.1, 60.0);
    num(n, "arsp_blend_mps", p.arsp_blend_mps, 0.0, 50.0);
    num(n, "arsp_trans_mps", p.arsp_trans_mps, 0.0, 60.0);
    num(n, "trans_min_tm_s", p.trans_min_tm_s, 0.0, 60.0);
    num(n, "f_tr_ol_tm_s", p.f_tr_ol_tm_s, 0.0, 60.0);
    num(n, "trans_timeout_s", p.trans_timeout_s, 0.0, 120.0);
    num(n, "trans_p2_dur_s", p.trans_p2_dur_s, 0.0, 30.0);
    num(n, "bt_tilt_dur_s", p.bt_tilt_dur_s, 0.0, 30.0);
    num(n, "b_trans_dur_s", p.b_trans_dur_s, 0.1, 120.0);
    num(n, "b_trans_ramp_s", p.b_trans_ramp_s, 0.0, 30.0);
    num(n, "b_dec_mss", p.b_dec_mss, 0.1, 10.0);
    num(n, "b_dec_i", p.b_dec_i, 0.0, 10.0);
    deg(n, "b_pitch_max_deg", p.b_pitch_max_rad, 0.0, 34.0);
    num(n, "b_exit_speed_mps", p.b_exit_speed_mps, 0.0, 30.0);
    deg(n, "transition_pitch_deg", p.transition_pitch_rad, -15.0, 15.0);
    num(n, "tilt_tolerance", p.tilt_tolerance, 0.0, 0.5);
  }
  {
    const auto n = sub(r, "allocation");
    auto& p = g.allocation;
    deg(n, "aileron_max_deg", p.aileron_max_rad, 0.0, 28.0);
    deg(n, "elevator_max_deg", p.elevator_max_rad, 0.0, 28.0);
    deg(n, "rudder_max_deg", p.rudder_max_rad, 0.0, 28.0);
    deg(n, "differential_tilt_max_deg", p.differential_tilt_max_rad, 0.0, 28.0);
    num(n, "cl_delta_a", p.cl_delta_a, -5.0, 5.0);
    num(n, "cm_delta_e", p.cm_delta_e, -10.0, 10.0);
    num(n, "cn_delta_r", p.cn_delta_r, -5.0, 5.0);
    num(n, "wing_area_m2", p.wing_area_m2, 1e-3, 100.0);
    num(n, "span_m", p.span_m, 1e-2, 100.0);
    num(n, "chord_m", p.chord_m, 1e-3, 10.0);
  }
  {
    const auto n = sub(r, "lift");
    num(n, "cl0", g.lift.cl0, -2.0, 2.0);
    num(n, "cl_alpha", g.lift.cl_alpha, 0.0, 10.0);
    num(n, "cl_max", g.lift.cl_max, 0.0, 3.0);
    num(n, "min_airspeed_mps", g.lift.min_airspeed_mps, 0.0, 30.0);
  }
  {
    const auto n = sub(r, "modes");
    auto& p = g.modes;
    num(n, "takeoff_speed_mps", p.takeoff_speed_mps, 0.1, 10.0);
    num(n, "takeoff_done_m", p.takeoff_done_m, 0.01, 10.0);
    num(n, "land_speed_mps", p.land_speed_mps, 0.1, 5.0);
    num(n, "waypoint_acceptance_m", p.waypoint_acceptance_m, 0.05, 100.0);
    num(n, "default_speed_mps", p.default_speed_mps, 0.1, 50.0);
    deg(n, "yaw_rate_max_deg_s", p.yaw_rate_max, 0.0, 1000.0);
    num(n, "hold_lock_speed_mps", p.hold_lock_speed_mps, 0.01, 10.0);
    const auto ld = sub(n, "land_detector");
    auto& l = p.land_detector;
    num(ld, "vertical_speed_max_mps", l.vertical_speed_max_mps, 0.01, 5.0);
    num(ld, "horizontal_speed_max_mps", l.horizontal_speed_max_mps, 0.01, 5.0);
    num(ld, "thrust_fraction", l.thrust_fraction, 0.05, 1.0);
    num(ld, "ground_contact_time_s", l.ground_contact_time_s, 0.0, 10.0);
    num(ld, "landed_time_s", l.landed_time_s, 0.0, 10.0);
    num(ld, "takeoff_height_m", l.takeoff_height_m, 0.01, 10.0);
  }
  try {
    g.validate();
  } catch (const ControlParameterError& e) {
    throw config::ConfigError(root.path().empty() ? std::string("<gains>") : root.path(), 0, 0, e.parameter(),
                              e.what());
  }
  return g;
}

ControlGains load_control_gains_file(const std::filesystem::path& file) {
  const auto doc = config::Document::load_file(file);
  ControlGains g;
  try {
    g = load_control_gains(doc.root());
  } catch (const config::ConfigError& e) {
    if (e.file() == doc.source()) throw;
    throw config::ConfigError(doc.source(), 0, 0, e.key(), e.reason());
  }
  doc.reject_unknown_keys();
  return g;
}

}  // namespace vdt::control
