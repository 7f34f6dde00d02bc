#include <string>

#include "vdt/control/gains.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

// The tables of the sets that live in gains.hpp; each controller's own set has its table beside the
// controller (e.g. TecsParams::table() in tecs.cpp). ControlGains::table() is the whole gains file.

const ParamSet<WingLiftParams>& WingLiftParams::table() {
  using P = WingLiftParams;
  using units::si;
  static const ParamSet<P> set{
      "lift",
      "Wing lift estimate that keeps the multicopter thrust from fighting the wing (used in every state).",
      {
          {"cl0", &P::cl0, si("-"), -2.0, 2.0, "CL at zero angle of attack"},
          {"cl_alpha", &P::cl_alpha, si("1/rad"), 0.0, 10.0, "lift slope"},
          {"cl_max", &P::cl_max, si("-"), 0.0, 3.0, "largest CL (stall near 10 deg)"},
          {"min_airspeed_mps", &P::min_airspeed_mps, si("m/s"), 0.0, 30.0,
           "no lift is counted below this airspeed"},
      }};
  return set;
}

void WingLiftParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

const ParamSet<ModeParams>& ModeParams::table() {
  using P = ModeParams;
  using units::si;
  static const ParamSet<P> set{
      "modes",
      "Flight modes: take-off, landing, waypoints, commanded yaw rate, hold after a back transition.",
      {
          {"takeoff_speed_mps", &P::takeoff_speed_mps, si("m/s"), 0.1, 10.0,
           "MPC_TKO_SPEED: climb speed of take-off"},
          {"takeoff_done_m", &P::takeoff_done_m, si("m"), 0.01, 10.0,
           "take-off ends (to Hold) within this of the take-off altitude, nearly still"},
          {"land_speed_mps", &P::land_speed_mps, si("m/s"), 0.1, 5.0,
           "MPC_LAND_SPEED: descent speed of landing"},
          {"waypoint_acceptance_m", &P::waypoint_acceptance_m, si("m"), 0.05, 100.0,
           "waypoint reached within this"},
          {"default_speed_mps", &P::default_speed_mps, si("m/s"), 0.1, 50.0,
           "speed of waypoints and position targets that give none"},
          {"yaw_rate_max_deg_s", &P::yaw_rate_max, units::kDegPerS, 0.0, 1000.0, "commanded yaw rate limit"},
          {"hold_lock_speed_mps", &P::hold_lock_speed_mps, si("m/s"), 0.01, 10.0,
           "hold after a back transition: the position is locked once this slow"},
      },
      {},
      {},
      {section("land_detector", &P::land_detector, &LandDetectorParams::table)}};
  return set;
}

void ModeParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

const ParamSet<MulticopterGains>& MulticopterGains::table() {
  using P = MulticopterGains;
  static const ParamSet<P> set{"multicopter",
                               "",
                               {},
                               {},
                               {},
                               {section("position", &P::position, &PositionControlParams::table),
                                section("velocity", &P::velocity, &VelocityControlParams::table),
                                section("thrust", &P::thrust, &ThrustControlParams::table),
                                section("attitude", &P::attitude, &AttitudeControlParams::table),
                                section("rate", &P::rate, &RateControlParams::table)}};
  return set;
}

const ParamSet<FixedWingGains>& FixedWingGains::table() {
  using P = FixedWingGains;
  static const ParamSet<P> set{
      "fixed_wing",
      "",
      {},
      {},
      {},
      {section("tecs", &P::tecs, &TecsParams::table), section("l1", &P::l1, &L1Params::table),
       section("attitude", &P::attitude, &FwAttitudeParams::table),
       section("rate", &P::rate, &RateControlParams::table),
       section("navigation", &P::navigation, &FwNavigationParams::table)}};
  return set;
}

const ParamSet<ControlGains>& ControlGains::table() {
  using P = ControlGains;
  static const ParamSet<P> set{
      "",
      "",
      {},
      {},
      {},
      {section("multicopter", &P::mc, &MulticopterGains::table),
       section("fixed_wing", &P::fw, &FixedWingGains::table), section("vtol", &P::vtol, &VtolParams::table),
       section("allocation", &P::allocation, &AllocatorParams::table),
       section("lift", &P::lift, &WingLiftParams::table), section("modes", &P::modes, &ModeParams::table)}};
  return set;
}

void ControlGains::validate() const {
  check_params(table(), *this, "");
}

ControlGains load_control_gains(const config::Node& root) {
  ControlGains g;
  load_params(ControlGains::table(), root, g);
  return g;
}

ControlGains load_control_gains_file(const std::filesystem::path& file) {
  const auto doc = config::Document::load_file(file);
  ControlGains g = load_control_gains(doc.root());
  doc.reject_unknown_keys();
  return g;
}

}  // namespace vdt::control
