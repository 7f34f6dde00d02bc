#include "vdt/dynamics/rigid_body.hpp"

#include <cmath>
#include <string>

#include "vdt/dynamics/errors.hpp"
#include "vdt/dynamics/quaternion.hpp"

namespace vdt::dynamics {
namespace {

void require_size(std::size_t n, const char* what) {
  require(n >= static_cast<std::size_t>(rb::kSize), "RigidBody", what, static_cast<double>(n),
          "state arrays need at least 13 elements");
}

}  // namespace

void RigidBodyState::pack(std::span<double> x) const {
  require_size(x.size(), "packed state size");
  for (int i = 0; i < 3; ++i) {
    x[rb::kPosition + i] = position_ned(i);
    x[rb::kVelocity + i] = velocity_body(i);
    x[rb::kRate + i] = rate_body(i);
  }
  quaternion_to_array(attitude, &x[rb::kQuaternion]);
}

RigidBodyState RigidBodyState::unpack(std::span<const double> x) {
  require_size(x.size(), "unpacked state size");
  RigidBodyState s;
  for (int i = 0; i < 3; ++i) {
    s.position_ned(i) = x[rb::kPosition + i];
    s.velocity_body(i) = x[rb::kVelocity + i];
    s.rate_body(i) = x[rb::kRate + i];
  }
  s.attitude = quaternion_from_array(&x[rb::kQuaternion]);
  return s;
}

RigidBody::RigidBody(MassProperties mass, RigidBodyOptions options)
    : mass_(std::move(mass)), options_(std::move(options)) {
  require(options_.gravity_ned.allFinite(), "RigidBody", "gravity_ned norm [m/s^2]",
          options_.gravity_ned.norm(), "must be finite");
  require(std::isfinite(options_.quaternion_norm_gain) && options_.quaternion_norm_gain >= 0.0, "RigidBody",
          "quaternion_norm_gain [1/s]", options_.quaternion_norm_gain, "must be finite and >= 0");
}

void RigidBody::derivative(std::span<const double> x, const Eigen::Vector3d& force_body,
                           const Eigen::Vector3d& moment_body, std::span<double> xdot) const {
  require_size(x.size(), "state size");
  derivative(x, force_body, moment_body, xdot, body_to_ned(&x[rb::kQuaternion]));
}

void RigidBody::derivative(std::span<const double> x, const Eigen::Vector3d& force_body,
                           const Eigen::Vector3d& moment_body, std::span<double> xdot,
                           const Eigen::Matrix3d& r) const {
  require_size(x.size(), "state size");
  require_size(xdot.size(), "derivative size");
  const Eigen::Map<const Eigen::Vector3d> v(&x[rb::kVelocity]);
  const Eigen::Map<const Eigen::Vector3d> w(&x[rb::kRate]);
  const double* q = &x[rb::kQuaternion];

  Eigen::Map<Eigen::Vector3d> position_dot(&xdot[rb::kPosition]);
  Eigen::Map<Eigen::Vector3d> velocity_dot(&xdot[rb::kVelocity]);
  Eigen::Map<Eigen::Vector3d> rate_dot(&xdot[rb::kRate]);
  position_dot = r * v;
  velocity_dot = force_body / mass_.mass() + r.transpose() * options_.gravity_ned - w.cross(v);

  // q_dot = 1/2 q ⊗ (0, w), written out for the scalar-first layout.
  const double qw = q[0], qx = q[1], qy = q[2], qz = q[3];
  const double p = w(0), qq = w(1), rr = w(2);
  const double norm_term = options_.quaternion_norm_gain * (1.0 - (qw * qw + qx * qx + qy * qy + qz * qz));
  xdot[rb::kQuaternion + 0] = 0.5 * (-qx * p - qy * qq - qz * rr) + norm_term * qw;
  xdot[rb::kQuaternion + 1] = 0.5 * (qw * p + qy * rr - qz * qq) + norm_term * qx;
  xdot[rb::kQuaternion + 2] = 0.5 * (qw * qq + qz * p - qx * rr) + norm_term * qy;
  xdot[rb::kQuaternion + 3] = 0.5 * (qw * rr + qx * qq - qy * p) + norm_term * qz;

  const Eigen::Matrix3d& inertia = mass_.inertia();
  rate_dot = mass_.inertia_inverse() * (moment_body - w.cross(inertia * w));
}

Eigen::Vector3d RigidBody::ned_velocity(std::span<const double> x) {
  require_size(x.size(), "state size");
  return body_to_ned(&x[rb::kQuaternion]) * Eigen::Map<const Eigen::Vector3d>(&x[rb::kVelocity]);
}

double RigidBody::rotational_kinetic_energy(std::span<const double> x) const {
  require_size(x.size(), "state size");
  const Eigen::Map<const Eigen::Vector3d> w(&x[rb::kRate]);
  return 0.5 * w.dot(mass_.inertia() * w);
}

Eigen::Vector3d RigidBody::angular_momentum_ned(std::span<const double> x) const {
  require_size(x.size(), "state size");
  const Eigen::Map<const Eigen::Vector3d> w(&x[rb::kRate]);
  return body_to_ned(&x[rb::kQuaternion]) * (mass_.inertia() * w);
}

}  // namespace vdt::dynamics
