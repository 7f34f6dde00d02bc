#pragma once
// SET_POSITION_TARGET_LOCAL_NED as PX4's mavlink receiver reads it: frames LOCAL_NED and BODY_NED only
// (BODY_NED: position ignored, velocity and acceleration rotated by the vehicle's yaw), ignored components
// become NaN, a message with no position, velocity or acceleration left is rejected, FORCE_SET with an
// acceleration is rejected. PX4 ignores time_boot_ms, so nothing here reads it.
#include <optional>
#include <string_view>

#include "vdt/control/setpoint.hpp"
#include "vdt/mavlink/messages_command.hpp"
#include "vdt/px4sim/params.hpp"

namespace vdt::px4sim {

enum class SetpointReject : std::uint8_t { kNone, kFrame, kNothingUsable, kForceWithAcceleration };
std::string_view name(SetpointReject r) noexcept;

struct DecodedSetpoint {
  std::optional<control::OffboardSetpoint> setpoint;  // empty when rejected
  SetpointReject reject = SetpointReject::kNone;
};

DecodedSetpoint decode_setpoint(const mavlink::SetPositionTargetLocalNed& m, double vehicle_yaw_rad);

// The firmware speed limits on a velocity setpoint: horizontal norm to MPC_XY_VEL_MAX (direction kept),
// vz to [-MPC_Z_VEL_MAX_UP, MPC_Z_VEL_MAX_DN]. NaN components stay NaN.
control::OffboardSetpoint limit_speed(control::OffboardSetpoint s, const Px4Params& p);

// Whether a setpoint leads up from where the vehicle is (the only kind that takes off in Offboard).
bool points_up(const control::OffboardSetpoint& s, double z_ned);

}  // namespace vdt::px4sim
