#include "vdt/px4sim/params.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "vdt/px4sim/errors.hpp"

namespace vdt::px4sim {

std::string_view name(OffboardLossAction a) noexcept {
  switch (a) {
    case OffboardLossAction::kHold: return "hold";
    case OffboardLossAction::kLand: return "land";
    case OffboardLossAction::kReturn: return "return";
  }
  return "?";
}

namespace {

using mavlink::MavParamType;

template <auto M>
double get_member(const Px4Params& p) {
  return static_cast<double>(p.*M);
}
template <auto M>
void set_member(Px4Params& p, double v) {
  using T = std::remove_reference_t<decltype(p.*M)>;
  p.*M = static_cast<T>(v);
}

// COM_OBL_RC_ACT is PX4's number; only the actions that run without RC are offered (PX4 accepts 0..7, but
// without an RC link Position/Altitude/Manual fall back to Return anyway, and Terminate/Disarm are not modelled).
double get_loss_action(const Px4Params& p) {
  switch (p.of_loss_action) {
    case OffboardLossAction::kReturn: return 3;
    case OffboardLossAction::kLand: return 4;
    case OffboardLossAction::kHold: return 5;
  }
  return 5;
}
void set_loss_action(Px4Params& p, double v) {
  p.of_loss_action = v == 3   ? OffboardLossAction::kReturn
                     : v == 4 ? OffboardLossAction::kLand
                              : OffboardLossAction::kHold;
}
constexpr std::array<ParamChoice, 3> kLossActions{{{"return", 3}, {"land", 4}, {"hold", 5}}};

#define VDT_PX4_MEMBER(m) &get_member<&Px4Params::m>, &set_member<&Px4Params::m>, {}

// The one definition of every parameter. Defaults and ranges are PX4's unless the comment says otherwise.
const std::array<ParamDef, 14> kTable{{
    {"MAV_SYS_ID", MavParamType::int32, 1, 1, 250, "", "MAVLink system id of this vehicle", true,
     VDT_PX4_MEMBER(sysid)},
    {"MAV_COMP_ID", MavParamType::int32, 1, 1, 250, "", "MAVLink component id of the autopilot", true,
     VDT_PX4_MEMBER(compid)},
    {"COM_OF_LOSS_T", MavParamType::real32, 1.0, 0.1, 60.0, "s",
     "Time without an Offboard setpoint before the loss failsafe (PX4 allows 0..60)", false,
     VDT_PX4_MEMBER(of_loss_timeout_s)},
    {"COM_OBL_RC_ACT", MavParamType::int32, 5, 3, 5, "",
     "Offboard loss action: 3 Return, 4 Land, 5 Hold (PX4's default 0 Position needs RC; 0..2, 6, 7 refused)", false,
     &get_loss_action, &set_loss_action, kLossActions},
    {"COM_DISARM_PRFLT", MavParamType::real32, 10.0, -1.0, 3600.0, "s",
     "Auto-disarm after arming without takeoff (0 or less: never)", false, VDT_PX4_MEMBER(disarm_preflight_s)},
    {"COM_DISARM_LAND", MavParamType::real32, 2.0, -1.0, 20.0, "s",
     "Auto-disarm after landing (0 or less: never)", false, VDT_PX4_MEMBER(disarm_land_s)},
    {"MPC_XY_VEL_MAX", MavParamType::real32, 3.0, 0.1, 20.0, "m/s",
     "Horizontal speed limit (default 3 m/s: the seed's firmware; PX4's is 12). Live for Offboard velocity "
     "setpoints; the position loop (position setpoints, missions) takes it at the next start",
     false, VDT_PX4_MEMBER(xy_vel_max_mps)},
    {"MPC_Z_VEL_MAX_UP", MavParamType::real32, 3.0, 0.1, 8.0, "m/s",
     "Climb speed limit (live for Offboard velocity setpoints; the position loop at the next start)", false,
     VDT_PX4_MEMBER(z_vel_max_up_mps)},
    {"MPC_Z_VEL_MAX_DN", MavParamType::real32, 1.5, 0.1, 4.0, "m/s",
     "Descent speed limit (live for Offboard velocity setpoints; the position loop at the next start)", false,
     VDT_PX4_MEMBER(z_vel_max_down_mps)},
    {"MPC_LAND_SPEED", MavParamType::real32, 0.7, 0.2, 4.0, "m/s", "Descent speed of Land and Return", false,
     VDT_PX4_MEMBER(land_speed_mps)},
    {"MIS_TAKEOFF_ALT", MavParamType::real32, 2.5, 0.5, 100.0, "m",
     "Takeoff altitude above home (NAV_TAKEOFF without an altitude, a mission started on the ground)", false,
     VDT_PX4_MEMBER(takeoff_altitude_m)},
    {"RTL_RETURN_ALT", MavParamType::real32, 10.0, 0.0, 500.0, "m", "Return altitude above home", false,
     VDT_PX4_MEMBER(rtl_altitude_m)},
    {"NAV_ACC_RAD", MavParamType::real32, 2.0, 0.05, 200.0, "m",
     "Horizontal acceptance radius of a mission waypoint without its own (PX4's default 10 m suits larger "
     "vehicles)",
     false, VDT_PX4_MEMBER(acceptance_radius_m)},
    {"NAV_MC_ALT_RAD", MavParamType::real32, 0.8, 0.05, 200.0, "m",
     "Vertical acceptance radius of a multicopter mission waypoint", false, VDT_PX4_MEMBER(altitude_radius_m)},
}};

#undef VDT_PX4_MEMBER

std::string format(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

}  // namespace

std::string ParamDef::refusal(double value) const {
  if (!std::isfinite(value)) return "not a finite number";
  if (is_integer() && value != std::floor(value)) return format(value) + " is not an integer";
  if (value < min || value > max) {
    return format(value) + " is outside [" + format(min) + ", " + format(max) + "]" + (unit.empty() ? "" : " ") +
           std::string(unit);
  }
  return {};
}

std::span<const ParamDef> px4_param_table() noexcept { return kTable; }

const ParamDef* find_param(std::string_view n) noexcept {
  for (const ParamDef& d : kTable) {
    if (d.name == n) return &d;
  }
  return nullptr;
}

Px4Params::Px4Params() {
  for (const ParamDef& d : kTable) d.set(*this, d.default_value);
}

namespace {
void require(std::string_view parameter, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw Px4ParameterError(std::string(parameter), v,
                            "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}
}  // namespace

void Px4Params::validate() const {
  for (const ParamDef& d : kTable) {
    const double v = d.get(*this);
    if (const std::string why = d.refusal(v); !why.empty()) throw Px4ParameterError(std::string(d.name), v, why);
  }
  require("offboard_min_rate_hz", offboard_min_rate_hz, 0.5, 100.0);
  require("home.lat", home_lat_rad, -std::numbers::pi / 2, std::numbers::pi / 2);
  require("home.lon", home_lon_rad, -std::numbers::pi, std::numbers::pi);
  require("home.alt", home_alt_m, -500.0, 9000.0);
}

Px4Params load_px4_params(const config::Node& px4, Px4Params p) {
  for (const ParamDef& d : kTable) {
    const auto n = px4.find(d.name);
    if (!n) continue;
    double v = 0.0;
    bool named = false;
    if (!d.choices.empty()) {
      const std::string word = n->as<std::string>();
      for (const ParamChoice& c : d.choices) {
        if (c.name == word) {
          v = c.value;
          named = true;
        }
      }
    }
    if (!named) v = n->as<double>();
    if (const std::string why = d.refusal(v); !why.empty()) {
      std::string names;
      for (const ParamChoice& c : d.choices) names += (names.empty() ? "" : ", ") + std::string(c.name);
      n->fail(why + (names.empty() ? "" : " (or one of: " + names + ")"));
    }
    d.set(p, v);
  }
  p.validate();
  return p;
}

}  // namespace vdt::px4sim
