#pragma once
// The PX4 parameters the stand-in honours, by their PX4 names (SI units; COM_* times in seconds).
#include <cstdint>
#include <string_view>

#include "vdt/config/config.hpp"

namespace vdt::px4sim {

// COM_OBL_RC_ACT subset that can run without an RC link (px4.md: bridges set Hold or Land explicitly).
enum class OffboardLossAction : std::uint8_t { kHold, kLand, kReturn };
std::string_view name(OffboardLossAction a) noexcept;

struct Px4Params {
  std::uint8_t sysid = 1;   // MAV_SYS_ID
  std::uint8_t compid = 1;  // MAV_COMP_ID (autopilot 1)
  double of_loss_timeout_s = 1.0;                        // COM_OF_LOSS_T
  OffboardLossAction of_loss_action = OffboardLossAction::kHold;  // COM_OBL_RC_ACT (5 Hold, 4 Land, 3 Return)
  double disarm_preflight_s = 10.0;  // COM_DISARM_PRFLT (0 or less: never)
  double disarm_land_s = 2.0;        // COM_DISARM_LAND (0 or less: never)
  double xy_vel_max_mps = 3.0;       // MPC_XY_VEL_MAX: the seed's firmware limited speed to 3 m/s
  double z_vel_max_up_mps = 3.0;     // MPC_Z_VEL_MAX_UP
  double z_vel_max_down_mps = 1.5;   // MPC_Z_VEL_MAX_DN
  double takeoff_altitude_m = 2.5;   // MIS_TAKEOFF_ALT (above home)
  double rtl_altitude_m = 10.0;      // RTL_RETURN_ALT (above home)
  double land_speed_mps = 0.7;       // MPC_LAND_SPEED
  // Setpoints must arrive at least at this rate before Offboard is entered (px4.md: >= 2 Hz).
  double offboard_min_rate_hz = 2.0;
  // GLOBAL_POSITION_INT origin: the local NED origin at this geodetic point (degrees only in files).
  double home_lat_rad = 0.6178465552059926;   // 35.4 deg N
  double home_lon_rad = 2.4130921030297224;   // 138.26 deg E
  double home_alt_m = 100.0;                   // AMSL of the local origin

  void validate() const;  // throws Px4ParameterError
};

// Reads the `px4` mapping (keys are the PX4 names: COM_OF_LOSS_T, COM_OBL_RC_ACT: hold|land|return, ...).
// Every key is optional; values out of range throw config::ConfigError naming file, line and key.
Px4Params load_px4_params(const config::Node& px4, Px4Params defaults = {});

}  // namespace vdt::px4sim
