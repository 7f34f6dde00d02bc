#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

#include "vdt/dynamics/mass_properties.hpp"

namespace vdt::dynamics {

// Layout of the 13 rigid-body states at the head of any state vector. Velocity is in body axes
// (u, v, w) because forces, aerodynamic angles and the seed paper's equations all live there; the
// NED velocity is R * v_body (ned_velocity()).
namespace rb {
inline constexpr int kPosition = 0;    // x, y, z NED [m]
inline constexpr int kVelocity = 3;    // u, v, w body FRD [m/s]
inline constexpr int kQuaternion = 6;  // w, x, y, z body-to-NED (Hamilton, scalar first)
inline constexpr int kRate = 10;       // p, q, r body FRD [rad/s]
inline constexpr int kSize = 13;
}  // namespace rb

inline constexpr double kStandardGravity = 9.80665;  // g0 [m/s^2], kp2.md / ISA

struct RigidBodyState {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_body = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rate_body = Eigen::Vector3d::Zero();

  // Writes the 13 states into x[0..12]; reads them back from any array of at least 13 values.
  void pack(std::span<double> x) const;
  static RigidBodyState unpack(std::span<const double> x);
};

struct RigidBodyOptions {
  Eigen::Vector3d gravity_ned{0.0, 0.0, kStandardGravity};
  // Gain k [1/s] of the term k (1 - |q|^2) q added to the quaternion rate: it pulls the norm back
  // to 1 with time constant 1/(2k) without changing the rotation. 2 s^-1 is far below the step-size
  // limit of either integrator (|eigenvalue| 2k = 4 s^-1) yet removes drift within a second.
  double quaternion_norm_gain = 2.0;
};

// Newton-Euler rigid body about its CG. The caller supplies the total external force in body axes
// EXCLUDING gravity (aerodynamics, thrust, ground contact) and the total moment about the CG; gravity
// is added here from gravity_ned so that hover and free fall need no special case.
class RigidBody {
 public:
  explicit RigidBody(MassProperties mass, RigidBodyOptions options = {});

  const MassProperties& mass_properties() const { return mass_; }
  const RigidBodyOptions& options() const { return options_; }

  // xdot[0..12] from x[0..12]: p_dot = R v, v_dot = F/m + R^T g - w x v,
  // q_dot = 1/2 q ⊗ (0, w) + k (1 - |q|^2) q, I w_dot = M - w x (I w). No allocation.
  void derivative(std::span<const double> x, const Eigen::Vector3d& force_body,
                  const Eigen::Vector3d& moment_body, std::span<double> xdot) const;
  // The same with R = body_to_ned(q) already built by the caller (a vehicle model needs it for the air data
  // too), so it is built once per derivative.
  void derivative(std::span<const double> x, const Eigen::Vector3d& force_body,
                  const Eigen::Vector3d& moment_body, std::span<double> xdot,
                  const Eigen::Matrix3d& body_to_ned_matrix) const;

  // Diagnostics on a state array (at least 13 values).
  static Eigen::Vector3d ned_velocity(std::span<const double> x);
  double rotational_kinetic_energy(std::span<const double> x) const;
  Eigen::Vector3d angular_momentum_ned(std::span<const double> x) const;

 private:
  MassProperties mass_;
  RigidBodyOptions options_;
};

}  // namespace vdt::dynamics
