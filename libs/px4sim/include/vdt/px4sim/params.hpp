#pragma once
// The PX4 parameters the stand-in honours, by their PX4 names (SI units; COM_* times in seconds), and the one
// table that defines each of them: name, MAVLink type, default, range, unit and description. The table drives
// the defaults of Px4Params, the YAML loader, validation, the parameter protocol (PARAM_VALUE, PARAM_SET) and
// the table in docs/VEHICLE_SIM.md (a test compares them), as PX4's *_params.yaml files do.
#include <cstdint>
#include <span>
#include <string_view>

#include "vdt/config/config.hpp"
#include "vdt/mavlink/messages_protocol.hpp"

namespace vdt::px4sim {

// COM_OBL_RC_ACT subset that can run without an RC link (px4.md: bridges set Hold or Land explicitly).
enum class OffboardLossAction : std::uint8_t { kHold, kLand, kReturn };
std::string_view name(OffboardLossAction a) noexcept;

struct Px4Params {
  Px4Params();  // every table parameter at its default

  std::uint8_t sysid;   // MAV_SYS_ID
  std::uint8_t compid;  // MAV_COMP_ID (autopilot 1)
  double of_loss_timeout_s;             // COM_OF_LOSS_T
  OffboardLossAction of_loss_action;    // COM_OBL_RC_ACT (5 Hold, 4 Land, 3 Return)
  double disarm_preflight_s;  // COM_DISARM_PRFLT (0 or less: never)
  double disarm_land_s;       // COM_DISARM_LAND (0 or less: never)
  double xy_vel_max_mps;      // MPC_XY_VEL_MAX: the seed's firmware limited speed to 3 m/s
  double z_vel_max_up_mps;    // MPC_Z_VEL_MAX_UP
  double z_vel_max_down_mps;  // MPC_Z_VEL_MAX_DN
  double takeoff_altitude_m;  // MIS_TAKEOFF_ALT (above home)
  double rtl_altitude_m;      // RTL_RETURN_ALT (above home)
  double land_speed_mps;      // MPC_LAND_SPEED
  double acceptance_radius_m;  // NAV_ACC_RAD: a mission waypoint is reached within this horizontal distance
  double altitude_radius_m;    // NAV_MC_ALT_RAD: ... and within this vertical distance

  // Not PX4 parameters (no PARAM_* access): the stand-in's own settings.
  // Setpoints must arrive at least at this rate before Offboard is entered (px4.md: >= 2 Hz).
  double offboard_min_rate_hz = 2.0;
  // GLOBAL_POSITION_INT origin: the local NED origin at this geodetic point (degrees only in files).
  double home_lat_rad = 0.6178465552059926;   // 35.4 deg N
  double home_lon_rad = 2.4130921030297224;   // 138.26 deg E
  double home_alt_m = 100.0;                   // AMSL of the local origin

  void validate() const;  // throws Px4ParameterError
};

// PX4's addressing rule: a message is for this vehicle when its target system is MAV_SYS_ID or 0 (broadcast)
// and its target component MAV_COMP_ID or 0.
inline bool addressed_to(const Px4Params& p, std::uint8_t target_system, std::uint8_t target_component) noexcept {
  return (target_system == 0 || target_system == p.sysid) &&
         (target_component == 0 || target_component == p.compid);
}

// A named value of an integer parameter (COM_OBL_RC_ACT 5 = "hold"); YAML files may use the name.
struct ParamChoice {
  std::string_view name;
  double value;
};

struct ParamDef {
  std::string_view name;  // PX4's name, at most 16 characters (param_id)
  mavlink::MavParamType type;  // int32 or real32, as PX4 declares it
  double default_value;
  double min;
  double max;
  std::string_view unit;
  std::string_view description;
  bool reboot_required;  // a PARAM_SET takes effect at the next start only (PX4's reboot_required)
  double (*get)(const Px4Params&);
  void (*set)(Px4Params&, double);
  std::span<const ParamChoice> choices;  // empty: a plain number

  [[nodiscard]] bool is_integer() const noexcept { return type != mavlink::MavParamType::real32; }
  // Why `value` cannot be taken (out of range, not an integer, not a finite number); empty when it can.
  [[nodiscard]] std::string refusal(double value) const;
};

// Every parameter, in the order of PARAM_REQUEST_LIST (index = position).
std::span<const ParamDef> px4_param_table() noexcept;
// nullptr for a name that is not in the table.
const ParamDef* find_param(std::string_view name) noexcept;

// Reads the `px4` mapping (keys are the table's names; COM_OBL_RC_ACT also hold|land|return). Every key is
// optional; values out of range throw config::ConfigError naming file, line and key.
Px4Params load_px4_params(const config::Node& px4, Px4Params defaults = {});

}  // namespace vdt::px4sim
