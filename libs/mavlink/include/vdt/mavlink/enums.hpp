#pragma once

// The MAVLink enumerations the twin uses (common.xml / minimal.xml). Value enums are scoped enums over the
// wire type, so an unknown value received from a newer peer survives decode and re-encode unchanged.
// Bitmasks are integer constants because they are combined.

#include <cstdint>

namespace vdt::mavlink {

// POSITION_TARGET_TYPEMASK: a set bit means "ignore this component".
namespace typemask {
inline constexpr std::uint16_t x_ignore = 1;
inline constexpr std::uint16_t y_ignore = 2;
inline constexpr std::uint16_t z_ignore = 4;
inline constexpr std::uint16_t vx_ignore = 8;
inline constexpr std::uint16_t vy_ignore = 16;
inline constexpr std::uint16_t vz_ignore = 32;
inline constexpr std::uint16_t ax_ignore = 64;
inline constexpr std::uint16_t ay_ignore = 128;
inline constexpr std::uint16_t az_ignore = 256;
inline constexpr std::uint16_t force_set = 512;
inline constexpr std::uint16_t yaw_ignore = 1024;
inline constexpr std::uint16_t yaw_rate_ignore = 2048;

inline constexpr std::uint16_t position_ignore = x_ignore | y_ignore | z_ignore;
inline constexpr std::uint16_t velocity_ignore = vx_ignore | vy_ignore | vz_ignore;
inline constexpr std::uint16_t acceleration_ignore = ax_ignore | ay_ignore | az_ignore;

// Presets named by what is *used*.
inline constexpr std::uint16_t velocity_yaw = position_ignore | acceleration_ignore | yaw_rate_ignore;
inline constexpr std::uint16_t velocity_yaw_rate = position_ignore | acceleration_ignore | yaw_ignore;
inline constexpr std::uint16_t position_yaw = velocity_ignore | acceleration_ignore | yaw_rate_ignore;
inline constexpr std::uint16_t position_velocity_yaw = acceleration_ignore | yaw_rate_ignore;
}  // namespace typemask

enum class MavFrame : std::uint8_t {
  global = 0,
  local_ned = 1,
  mission = 2,
  global_relative_alt = 3,
  local_enu = 4,
  global_int = 5,
  global_relative_alt_int = 6,
  local_offset_ned = 7,
  body_ned = 8,
  body_offset_ned = 9,
  global_terrain_alt = 10,
  global_terrain_alt_int = 11,
  body_frd = 12,
  local_frd = 20,
  local_flu = 21,
};

// MAV_MODE_FLAG bits of HEARTBEAT.base_mode.
namespace mode_flag {
inline constexpr std::uint8_t custom_mode_enabled = 1;
inline constexpr std::uint8_t test_enabled = 2;
inline constexpr std::uint8_t auto_enabled = 4;
inline constexpr std::uint8_t guided_enabled = 8;
inline constexpr std::uint8_t stabilize_enabled = 16;
inline constexpr std::uint8_t hil_enabled = 32;
inline constexpr std::uint8_t manual_input_enabled = 64;
inline constexpr std::uint8_t safety_armed = 128;
}  // namespace mode_flag

enum class MavCmd : std::uint16_t {
  nav_waypoint = 16,  // param1: hold s, param2: acceptance radius m
  nav_return_to_launch = 20,
  nav_land = 21,
  nav_takeoff = 22,  // param7: altitude
  nav_vtol_takeoff = 84,
  nav_vtol_land = 85,
  do_set_mode = 176,  // param1: base mode flags, param2: custom main mode, param3: custom sub mode
  do_change_speed = 178,
  do_reposition = 192,
  mission_start = 300,  // param1: first item, param2: last item
  component_arm_disarm = 400,  // param1: 1 arm / 0 disarm, param2: kArmDisarmForce forces
  set_message_interval = 511,  // param1: message id, param2: interval in microseconds
  request_message = 512,
  request_autopilot_capabilities = 520,  // older ground stations; answered with AUTOPILOT_VERSION
  do_vtol_transition = 3000,  // param1: target MavVtolState (mc or fw)
};

// COMPONENT_ARM_DISARM param2 value that bypasses the pre-arm checks.
inline constexpr float kArmDisarmForce = 21196.0F;

enum class MavResult : std::uint8_t {
  accepted = 0,
  temporarily_rejected = 1,
  denied = 2,
  unsupported = 3,
  failed = 4,
  in_progress = 5,
  cancelled = 6,
};

enum class MavType : std::uint8_t {
  generic = 0,
  fixed_wing = 1,
  quadrotor = 2,
  gcs = 6,
  onboard_controller = 18,
  vtol_tailsitter_duorotor = 19,
  vtol_tailsitter_quadrotor = 20,
  vtol_tiltrotor = 21,
  vtol_fixedrotor = 22,
  vtol_tailsitter = 23,
};

constexpr bool is_vtol(MavType t) noexcept {
  const auto v = static_cast<std::uint8_t>(t);
  return v >= 19 && v <= 23;
}

enum class MavAutopilot : std::uint8_t { generic = 0, invalid = 8, px4 = 12 };

enum class MavState : std::uint8_t {
  uninit = 0,
  boot = 1,
  calibrating = 2,
  standby = 3,
  active = 4,
  critical = 5,
  emergency = 6,
  poweroff = 7,
  flight_termination = 8,
};

enum class MavLandedState : std::uint8_t {
  undefined = 0,
  on_ground = 1,
  in_air = 2,
  takeoff = 3,
  landing = 4
};

enum class MavVtolState : std::uint8_t {
  undefined = 0,
  transition_to_fw = 1,
  transition_to_mc = 2,
  mc = 3,
  fw = 4,
};

enum class MavComponent : std::uint8_t {
  all = 0,
  autopilot1 = 1,
  missionplanner = 190,
  onboard_computer = 191,
};

// STATUSTEXT.severity (RFC 5424 levels).
enum class MavSeverity : std::uint8_t {
  emergency = 0,
  alert = 1,
  critical = 2,
  error = 3,
  warning = 4,
  notice = 5,
  info = 6,
  debug = 7,
};

// Message ids that are not in the typed set but matter to link policy (unsigned allow-list).
namespace msgid {
inline constexpr std::uint32_t radio_status = 109;
inline constexpr std::uint32_t adsb_vehicle = 246;
inline constexpr std::uint32_t collision = 247;
}  // namespace msgid

}  // namespace vdt::mavlink
