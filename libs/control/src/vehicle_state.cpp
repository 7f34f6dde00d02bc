#include "vdt/control/vehicle_state.hpp"

#include <cmath>

#include "vdt/control/errors.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/vehicle/state_layout.hpp"

namespace vdt::control {

Eigen::Vector3d VehicleState::air_velocity() const {
  if (air_velocity_body.allFinite()) return air_velocity_body;
  return attitude.conjugate() * velocity_ned;
}

double VehicleState::yaw() const {
  const Eigen::Matrix3d r = attitude.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

VehicleState state_from_simulation(double time_s, std::span<const double> x,
                                   const vehicle::Kp2Outputs& outputs) {
  if (x.size() != static_cast<std::size_t>(vehicle::layout::kSize)) {
    throw CommandError("state_from_simulation", "state vector must have 25 elements");
  }
  namespace L = vehicle::layout;
  VehicleState s;
  s.time_s = time_s;
  s.position_ned = Eigen::Vector3d(x[0], x[1], x[2]);
  s.attitude = dynamics::quaternion_from_array(x.data() + L::kQuaternion).normalized();
  const Eigen::Vector3d v_body(x[L::kVelocity], x[L::kVelocity + 1], x[L::kVelocity + 2]);
  s.velocity_ned = s.attitude * v_body;
  s.body_rate = Eigen::Vector3d(x[L::kRate], x[L::kRate + 1], x[L::kRate + 2]);
  // dv_ned/dt = R (v_body_dot + omega x v_body)
  s.acceleration_ned = s.attitude * (outputs.linear_acceleration_body + s.body_rate.cross(v_body));
  s.air_velocity_body = outputs.air_velocity_body;
  s.tilt_rad = {x[L::tilt(0)], x[L::tilt(1)]};
  s.battery_voltage_v = outputs.propulsion.battery.terminal_v;
  return s;
}

}  // namespace vdt::control
