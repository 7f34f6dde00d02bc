#pragma once
// What the autopilot knows about the vehicle each cycle: an estimate (the twin's state or the vehicle's
// own navigation solution). Optional quantities are NaN when unknown.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <span>

#include "vdt/vehicle/kp2_model.hpp"

namespace vdt::control {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct VehicleState {
  double time_s = 0.0;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body-to-NED
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();           // p, q, r (FRD)
  // Optional: kinematic acceleration dv/dt in NED (D term of the velocity loop; else differentiated).
  Eigen::Vector3d acceleration_ned = Eigen::Vector3d::Constant(kNaN);
  // Optional: CG velocity relative to the air, body FRD (else the ground velocity, i.e. calm air).
  Eigen::Vector3d air_velocity_body = Eigen::Vector3d::Constant(kNaN);
  std::array<double, 2> tilt_rad{kNaN, kNaN};  // measured front tilt (left, right); NaN: the command
  double battery_voltage_v = kNaN;             // loaded bus voltage; NaN: the motor reference voltage
  double air_density_kgm3 = 1.225;

  // Air velocity in body axes: the estimate if given, else the ground velocity.
  Eigen::Vector3d air_velocity() const;
  double airspeed() const { return air_velocity().norm(); }
  double yaw() const;
};

// The full truth of a simulated KP-2 (layout:: state vector, and its telemetry for the optional fields).
VehicleState state_from_simulation(double time_s, std::span<const double> x,
                                   const vehicle::Kp2Outputs& outputs);

}  // namespace vdt::control
