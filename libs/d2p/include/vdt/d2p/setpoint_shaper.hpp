#pragma once

// Twin state -> SET_POSITION_TARGET_LOCAL_NED. The twin's state is mapped into the aircraft's local frame with
// the engagement offset and clamped to the aircraft's firmware envelope, so that the aircraft is never asked
// for more than its firmware would fly: velocity within the horizontal and up/down limits, and a position
// setpoint no further from the aircraft than the lead that the firmware's position loop turns into at most
// those speeds. A non-finite input gives no setpoint at all, never a partial or zeroed one.

#include <cstdint>
#include <optional>

#include "vdt/d2p/types.hpp"
#include "vdt/mavlink/messages_command.hpp"

namespace vdt::d2p {

// The aircraft firmware's envelope (PX4 MPC_XY_VEL_MAX, MPC_Z_VEL_MAX_UP, MPC_Z_VEL_MAX_DN) and the lead
// distances. PX4's position loop commands v = K_p * error (MPC_XY_P 0.95, MPC_Z_P 1.0), so a lead of
// v_max / K_p keeps the implied speed within v_max.
struct FirmwareLimits {
  double max_horizontal_speed_mps = 3.0;  // the seed's firmware limit
  double max_up_speed_mps = 3.0;
  double max_down_speed_mps = 1.5;
  double max_horizontal_lead_m = 3.0;
  double max_up_lead_m = 3.0;
  double max_down_lead_m = 1.5;

  // Throws D2pError naming the first limit that is not finite and positive.
  void validate() const;
};

// The type masks the bridge sends: what PX4 accepts as proof of life and always with yaw.
namespace masks {
inline constexpr std::uint16_t position_velocity_yaw = 0x09C0;
inline constexpr std::uint16_t velocity_yaw = 0x09C7;
inline constexpr std::uint16_t position_yaw = 0x09F8;
}  // namespace masks

// Throws D2pError unless mask is one of masks::*.
void check_type_mask(std::uint16_t mask);
bool uses_position(std::uint16_t mask);
bool uses_velocity(std::uint16_t mask);

// One setpoint in the aircraft's frame, as it goes on the wire. Unused components are zero.
struct Setpoint {
  std::uint16_t type_mask = masks::position_velocity_yaw;
  std::uint8_t coordinate_frame = 1;  // MAV_FRAME_LOCAL_NED
  Eigen::Vector3f position_ned_m = Eigen::Vector3f::Zero();
  Eigen::Vector3f velocity_ned_mps = Eigen::Vector3f::Zero();
  float yaw_rad = 0.0F;
  bool clamped = false;
  std::int64_t twin_stamp_ns = 0;
};

enum class ShapeRefusal : std::uint8_t { none, non_finite_twin, non_finite_offset, aircraft_position_unknown };

struct ShapeResult {
  std::optional<Setpoint> setpoint;
  ShapeRefusal refusal = ShapeRefusal::none;
};

class SetpointShaper {
 public:
  // Throws D2pError for a bad mask or bad limits.
  SetpointShaper(FirmwareLimits limits, std::uint16_t type_mask);

  // `offset` maps the twin's NED frame into the aircraft's (aircraft = twin + offset). `aircraft_position` is
  // needed when the mask uses position (the lead is measured from it); without it no setpoint is made.
  [[nodiscard]] ShapeResult shape(const TwinSample& twin, const Eigen::Vector3d& offset,
                                  const std::optional<Eigen::Vector3d>& aircraft_position) const;

  [[nodiscard]] const FirmwareLimits& limits() const noexcept { return limits_; }
  [[nodiscard]] std::uint16_t type_mask() const noexcept { return type_mask_; }

 private:
  FirmwareLimits limits_;
  std::uint16_t type_mask_;
};

// The MAVLink message for a setpoint; the targets are the aircraft's sysid/compid.
mavlink::SetPositionTargetLocalNed to_mavlink(const Setpoint& sp, std::uint32_t time_boot_ms,
                                              std::uint8_t target_system, std::uint8_t target_component);

}  // namespace vdt::d2p
