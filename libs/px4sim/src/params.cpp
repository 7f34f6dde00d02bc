#include "vdt/px4sim/params.hpp"

#include <cmath>
#include <numbers>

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
void require(const char* parameter, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    throw Px4ParameterError(parameter, v, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}
}  // namespace

void Px4Params::validate() const {
  if (sysid == 0) throw Px4ParameterError("MAV_SYS_ID", 0, "0 is the broadcast address");
  if (compid == 0) throw Px4ParameterError("MAV_COMP_ID", 0, "0 is the broadcast address");
  require("COM_OF_LOSS_T", of_loss_timeout_s, 0.1, 60.0);  // PX4's own range is 0..60
  require("COM_DISARM_PRFLT", disarm_preflight_s, -1.0, 3600.0);
  require("COM_DISARM_LAND", disarm_land_s, -1.0, 20.0);
  require("MPC_XY_VEL_MAX", xy_vel_max_mps, 0.1, 20.0);
  require("MPC_Z_VEL_MAX_UP", z_vel_max_up_mps, 0.1, 8.0);
  require("MPC_Z_VEL_MAX_DN", z_vel_max_down_mps, 0.1, 4.0);
  require("MIS_TAKEOFF_ALT", takeoff_altitude_m, 0.5, 100.0);
  require("RTL_RETURN_ALT", rtl_altitude_m, 0.0, 500.0);
  require("MPC_LAND_SPEED", land_speed_mps, 0.2, 4.0);
  require("offboard_min_rate_hz", offboard_min_rate_hz, 0.5, 100.0);
  require("home.lat", home_lat_rad, -std::numbers::pi / 2, std::numbers::pi / 2);
  require("home.lon", home_lon_rad, -std::numbers::pi, std::numbers::pi);
  require("home.alt", home_alt_m, -500.0, 9000.0);
}

Px4Params load_px4_params(const config::Node& px4, Px4Params p) {
  p.sysid = static_cast<std::uint8_t>(px4.get_in("MAV_SYS_ID", 1, 255, p.sysid));
  p.compid = static_cast<std::uint8_t>(px4.get_in("MAV_COMP_ID", 1, 255, p.compid));
  p.of_loss_timeout_s = px4.get_in("COM_OF_LOSS_T", 0.1, 60.0, p.of_loss_timeout_s);
  const std::string action = px4.get_choice("COM_OBL_RC_ACT", {"hold", "land", "return"},
                                            std::string(name(p.of_loss_action)));
  p.of_loss_action = action == "land"     ? OffboardLossAction::kLand
                     : action == "return" ? OffboardLossAction::kReturn
                                          : OffboardLossAction::kHold;
  p.disarm_preflight_s = px4.get_in("COM_DISARM_PRFLT", -1.0, 3600.0, p.disarm_preflight_s);
  p.disarm_land_s = px4.get_in("COM_DISARM_LAND", -1.0, 20.0, p.disarm_land_s);
  p.xy_vel_max_mps = px4.get_in("MPC_XY_VEL_MAX", 0.1, 20.0, p.xy_vel_max_mps);
  p.z_vel_max_up_mps = px4.get_in("MPC_Z_VEL_MAX_UP", 0.1, 8.0, p.z_vel_max_up_mps);
  p.z_vel_max_down_mps = px4.get_in("MPC_Z_VEL_MAX_DN", 0.1, 4.0, p.z_vel_max_down_mps);
  p.takeoff_altitude_m = px4.get_in("MIS_TAKEOFF_ALT", 0.5, 100.0, p.takeoff_altitude_m);
  p.rtl_altitude_m = px4.get_in("RTL_RETURN_ALT", 0.0, 500.0, p.rtl_altitude_m);
  p.land_speed_mps = px4.get_in("MPC_LAND_SPEED", 0.2, 4.0, p.land_speed_mps);
  p.validate();
  return p;
}

}  // namespace vdt::px4sim
