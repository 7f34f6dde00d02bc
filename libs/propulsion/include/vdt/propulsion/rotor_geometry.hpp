#pragma once
// Where a rotor sits, which way it spins and where its thrust points (body FRD, about the CG).

#include <Eigen/Core>
#include <array>
#include <string>

namespace vdt::propulsion {

// Seen from the side the thrust points to (from above for a lifting rotor). A counter-clockwise
// rotor's angular velocity points along the thrust axis; its reaction torque on the airframe
// points against it (a CCW lifting rotor yaws the airframe nose-right, +r).
enum class SpinDirection { kCounterClockwise = 1, kClockwise = -1 };

inline double spinSign(SpinDirection s) {
  return s == SpinDirection::kCounterClockwise ? 1.0 : -1.0;
}

struct RotorGeometry {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // hub (tilt pivot) relative to the CG
  SpinDirection spin = SpinDirection::kCounterClockwise;
  int tilt_actuator = -1;  // index of the tilt actuator driving it, -1 for a fixed rotor
  // Thrust direction at delta_t = 0 (cruise) and at delta_t = pi/2 (VTOL); a fixed rotor always
  // uses axis_vtol. axis(delta_t) = cos(delta_t) axis_cruise + sin(delta_t) axis_vtol.
  Eigen::Vector3d axis_cruise = Eigen::Vector3d::UnitX();
  Eigen::Vector3d axis_vtol = -Eigen::Vector3d::UnitZ();

  void validate(const std::string& name, int tilt_actuators) const;  // throws ParameterError

  Eigen::Vector3d axis(double tilt_rad) const;
  Eigen::Vector3d axisRate(double tilt_rad, double tilt_rate_rad_s) const;  // d axis / dt
};

// Rotor order follows PX4's quad-X motor numbering (outputs 1..4), spin directions as PX4 quad-X.
enum RotorIndex : int { kFrontRight = 0, kRearLeft = 1, kFrontLeft = 2, kRearRight = 3 };
enum TiltIndex : int { kTiltLeft = 0, kTiltRight = 1 };

// KP-2 layout. Positions: the public JSBSim-format model (kp2.md), provenance unverified.
// Spin directions: assumed (not published), PX4 quad-X: FR, RL counter-clockwise; FL, RR clockwise.
std::array<RotorGeometry, 4> kp2RotorLayout();

}  // namespace vdt::propulsion
