// The KP-2 as meshes built from the geometry file (libs/geometry): lofted lifting surfaces (wings, tip plates),
// bodies of revolution (fuselage, booms) and one rotor disc per rotor, in the body FRD frame. Rotors are kept
// apart so that they can tilt and spin with the state.
#pragma once

#include <vector>

#include "vdt/geometry/geometry.hpp"
#include "vdt/render/mesh.hpp"

namespace vdt::render {

struct RotorPart {
  Eigen::Vector3d hub_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  bool tilting = false;
  int spin = 1;  // +1 clockwise seen from above
};

struct VehicleModel {
  Mesh airframe;           // body frame, metres
  Mesh rotor;              // one rotor of unit radius: a thin disc and two blades, thrust along -z (up)
  std::vector<RotorPart> rotors;
  double span_m = 0.0;
};

struct VehicleStyle {
  Eigen::Vector4f wing{0.92F, 0.93F, 0.95F, 1.0F};
  Eigen::Vector4f body{0.75F, 0.78F, 0.82F, 1.0F};
  Eigen::Vector4f rotor{0.15F, 0.15F, 0.18F, 0.85F};
};

// Points per airfoil side and spanwise stations per section interval: enough to show camber and taper.
VehicleModel build_vehicle_model(const geometry::Geometry& geometry, const VehicleStyle& style = {},
                                 int points_per_side = 10, int spanwise_steps = 6);

// The rotation of a rotor's disc in the body frame: tilting rotors turn about body y from thrust-up
// (tilt = pi/2) to thrust-forward (tilt = 0); fixed rotors stay thrust-up.
Eigen::Matrix3d rotor_orientation(const RotorPart& rotor, double front_tilt_rad, double blade_phase_rad);

}  // namespace vdt::render
