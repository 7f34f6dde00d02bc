#include "vdt/control/setpoint.hpp"

#include "vdt/control/errors.hpp"

namespace vdt::control {

OffboardSetpoint apply_type_mask(std::uint16_t mask, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                                 const Eigen::Vector3d& acceleration, double yaw, double yaw_rate) {
  using namespace type_mask;
  OffboardSetpoint s;
  const std::uint16_t pos_bits[3] = {kIgnoreX, kIgnoreY, kIgnoreZ};
  const std::uint16_t vel_bits[3] = {kIgnoreVx, kIgnoreVy, kIgnoreVz};
  const std::uint16_t acc_bits[3] = {kIgnoreAx, kIgnoreAy, kIgnoreAz};
  for (int i = 0; i < 3; ++i) {
    if (!(mask & pos_bits[i])) s.position_ned[i] = position[i];
    if (!(mask & vel_bits[i])) s.velocity_ned[i] = velocity[i];
    if (!(mask & acc_bits[i])) s.acceleration_ned[i] = acceleration[i];
  }
  if (!(mask & kIgnoreYaw)) s.yaw_rad = yaw;
  if (!(mask & kIgnoreYawRate)) s.yaw_rate_rad_s = yaw_rate;
  if ((mask & kForceSet) && s.has_acceleration()) {
    throw CommandError("SET_POSITION_TARGET_LOCAL_NED", "FORCE_SET with an acceleration is not supported");
  }
  if (!s.has_position() && !s.has_velocity() && !s.has_acceleration()) {
    throw CommandError("SET_POSITION_TARGET_LOCAL_NED",
                       "type_mask " + std::to_string(mask) + " leaves no position, velocity or acceleration");
  }
  return s;
}

}  // namespace vdt::control
