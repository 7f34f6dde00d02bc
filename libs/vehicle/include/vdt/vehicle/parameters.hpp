#pragma once

#include <Eigen/Core>
#include <vector>

#include "vdt/dynamics/atmosphere.hpp"
#include "vdt/dynamics/mass_properties.hpp"
#include "vdt/propulsion/control_surfaces.hpp"
#include "vdt/propulsion/propulsion_system.hpp"

// Plain parameter structs of the assembled KP-2 model. Defaults are the KP-2 figures;
// config/vehicles/kp2.yaml restates them so that a "real aircraft" variant can be a second file
// (load_kp2_parameters).
namespace vdt::vehicle {

// Multipliers on the AeroDB coefficients (1 = database as generated). For calibrating against flight data.
struct AeroScales {
  double lift = 1.0;        // CL
  double drag = 1.0;        // CD
  double side_force = 1.0;  // CY
  double roll = 1.0;        // Cl
  double pitch = 1.0;       // Cm
  double yaw = 1.0;         // Cn
};

// Landing gear: contact points relative to the DESIGN CG (body FRD). The KP-2 gear geometry is not published;
// the default is four skid ends under the fuselage (assumed), 0.20 m below the CG.
struct GearParams {
  std::vector<Eigen::Vector3d> points_m{
      {0.35, -0.30, 0.20}, {0.35, 0.30, 0.20}, {-0.35, -0.30, 0.20}, {-0.35, 0.30, 0.20}};
  double static_deflection_m = 0.02;
  double mu_static = 0.8;
  double mu_kinetic = 0.6;
};

struct Kp2Parameters {
  double mass_kg = 11.828;  // seed paper MTOW
  // Seed paper; Ixz = -0.1564 read as the integral of xz dm (docs/DYNAMICS.md).
  dynamics::InertiaInput inertia{
      0.7816, 2.073, 1.423, 0.0, -0.1564, 0.0, dynamics::ProductConvention::kIntegral};
  // Actual CG relative to the design CG (body FRD). Every geometric input (AeroDB moment reference point,
  // rotor hubs, gear points) is given relative to the design CG and is shifted by this offset.
  Eigen::Vector3d cg_offset_m = Eigen::Vector3d::Zero();
  AeroScales aero_scale{};
  // Rotor positions in `propulsion.rotors` are relative to the design CG as well.
  propulsion::PropulsionParams propulsion{};
  propulsion::ControlSurfaceParams surfaces{};
  GearParams gear{};

  void validate() const;  // throws VehicleParameterError
};

}  // namespace vdt::vehicle
