#pragma once

#include "vdt/dynamics/rigid_body.hpp"
#include "vdt/propulsion/control_surfaces.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

// One state vector for the whole vehicle: rigid body, then propulsion, then control-surface servos.
namespace vdt::vehicle::layout {

inline constexpr int kRigidBody = 0;
inline constexpr int kPropulsion = dynamics::rb::kSize;                                // 13
inline constexpr int kSurfaces = kPropulsion + propulsion::PropulsionSystem::kStates;  // 21
inline constexpr int kSize = kSurfaces + propulsion::ControlSurfaceSystem::kStates;    // 25

inline constexpr int kVelocity = dynamics::rb::kVelocity;
inline constexpr int kRate = dynamics::rb::kRate;
inline constexpr int kQuaternion = dynamics::rb::kQuaternion;
inline constexpr int tilt(int actuator) {
  return kPropulsion + propulsion::PropulsionSystem::tiltIndex(actuator);
}
inline constexpr int omega(int rotor) {
  return kPropulsion + propulsion::PropulsionSystem::omegaIndex(rotor);
}
inline constexpr int kSoc = kPropulsion + propulsion::PropulsionSystem::kSoc;
inline constexpr int kRcVoltage = kPropulsion + propulsion::PropulsionSystem::kRcVoltage;
inline constexpr int surface(int i) {
  return kSurfaces + i;
}

}  // namespace vdt::vehicle::layout
