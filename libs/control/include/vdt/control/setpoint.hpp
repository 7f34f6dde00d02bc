#pragma once
// Offboard setpoints with the PX4 / MAVLink SET_POSITION_TARGET_LOCAL_NED type mask: ignored components are
// NaN; a setpoint with nothing left, or FORCE_SET with an acceleration, is rejected.
#include <Eigen/Core>
#include <cstdint>

#include "vdt/control/vehicle_state.hpp"

namespace vdt::control {

// POSITION_TARGET_TYPEMASK bits (a set bit means "ignore").
namespace type_mask {
inline constexpr std::uint16_t kIgnoreX = 1, kIgnoreY = 2, kIgnoreZ = 4;
inline constexpr std::uint16_t kIgnoreVx = 8, kIgnoreVy = 16, kIgnoreVz = 32;
inline constexpr std::uint16_t kIgnoreAx = 64, kIgnoreAy = 128, kIgnoreAz = 256;
inline constexpr std::uint16_t kForceSet = 512, kIgnoreYaw = 1024, kIgnoreYawRate = 2048;
inline constexpr std::uint16_t kPositionOnly = 0b0000'1101'1111'1000;  // position + yaw (3576)
inline constexpr std::uint16_t kVelocityOnly = 0b0000'1101'1100'0111;  // velocity + yaw (3527)
}  // namespace type_mask

struct OffboardSetpoint {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d acceleration_ned = Eigen::Vector3d::Constant(kNaN);
  double yaw_rad = kNaN;
  double yaw_rate_rad_s = kNaN;

  bool has_position() const { return position_ned.array().isFinite().any(); }
  bool has_velocity() const { return velocity_ned.array().isFinite().any(); }
  bool has_acceleration() const { return acceleration_ned.array().isFinite().any(); }
};

// Applies the mask to raw fields (all given, as in the MAVLink message). Throws CommandError when PX4 would
// reject the message.
OffboardSetpoint apply_type_mask(std::uint16_t mask, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                 const Eigen::Vector3d& acceleration, double yaw, double yaw_rate);

}  // namespace vdt::control
