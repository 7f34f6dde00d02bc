#include "vdt/propulsion/rotor_geometry.hpp"

#include <cmath>

#include "validation.hpp"

namespace vdt::propulsion {
namespace {

void requireUnit(const std::string& name, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) detail::requireFinite(detail::indexed(name, static_cast<std::size_t>(i)), v[i]);
  if (std::abs(v.norm() - 1.0) > 1e-9)
    throw ParameterError(name + ".norm", v.norm(), "must be a unit vector");
}

}  // namespace

void RotorGeometry::validate(const std::string& name, int tilt_actuators) const {
  for (int i = 0; i < 3; ++i) {
    detail::requireFinite(detail::indexed(name + ".position_m", static_cast<std::size_t>(i)), position_m[i]);
  }
  if (spin != SpinDirection::kClockwise && spin != SpinDirection::kCounterClockwise) {
    throw ParameterError(name + ".spin", static_cast<double>(static_cast<int>(spin)), "must be +1 or -1");
  }
  if (tilt_actuator < -1 || tilt_actuator >= tilt_actuators) {
    throw ParameterError(name + ".tilt_actuator", tilt_actuator,
                         "must be -1 (fixed) or below " + std::to_string(tilt_actuators));
  }
  requireUnit(name + ".axis_vtol", axis_vtol);
  requireUnit(name + ".axis_cruise", axis_cruise);
  const double dot = axis_vtol.dot(axis_cruise);
  if (std::abs(dot) > 1e-9) {
    throw ParameterError(name + ".axis_cruise.dot(axis_vtol)", dot, "tilt axes must be orthogonal");
  }
}

Eigen::Vector3d RotorGeometry::axis(double tilt) const {
  if (tilt_actuator < 0) return axis_vtol;
  return std::cos(tilt) * axis_cruise + std::sin(tilt) * axis_vtol;
}

Eigen::Vector3d RotorGeometry::axisRate(double tilt, double tilt_rate) const {
  if (tilt_actuator < 0) return Eigen::Vector3d::Zero();
  return tilt_rate * (-std::sin(tilt) * axis_cruise + std::cos(tilt) * axis_vtol);
}

std::array<RotorGeometry, 4> kp2RotorLayout() {
  std::array<RotorGeometry, 4> r{};
  r[kFrontRight].position_m = {0.474, 0.45, -0.053};
  r[kFrontRight].spin = SpinDirection::kCounterClockwise;
  r[kFrontRight].tilt_actuator = kTiltRight;
  r[kRearLeft].position_m = {-0.486, -0.45, -0.053};
  r[kRearLeft].spin = SpinDirection::kCounterClockwise;
  r[kFrontLeft].position_m = {0.474, -0.45, -0.053};
  r[kFrontLeft].spin = SpinDirection::kClockwise;
  r[kFrontLeft].tilt_actuator = kTiltLeft;
  r[kRearRight].position_m = {-0.486, 0.45, -0.053};
  r[kRearRight].spin = SpinDirection::kClockwise;
  return r;
}

}  // namespace vdt::propulsion
