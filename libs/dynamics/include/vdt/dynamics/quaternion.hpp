#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vdt::dynamics {

// Helpers for the scalar-first Hamilton quaternion [w, x, y, z] (body-to-NED) stored in state
// vectors. Eigen::Quaterniond stores x, y, z, w in memory, so every conversion goes through here.

inline Eigen::Quaterniond quaternion_from_array(const double* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

inline void quaternion_to_array(const Eigen::Quaterniond& q, double* wxyz) {
  wxyz[0] = q.w();
  wxyz[1] = q.x();
  wxyz[2] = q.y();
  wxyz[3] = q.z();
}

// Body-to-NED rotation matrix of a possibly non-unit quaternion (normalised first, because the
// integrator only keeps the norm near 1).
Eigen::Matrix3d body_to_ned(const double* wxyz);

// Yaw-pitch-roll (ZYX, aerospace) Euler angles [phi, theta, psi] in radians.
Eigen::Quaterniond quaternion_from_euler(double roll, double pitch, double yaw);
Eigen::Vector3d euler_from_quaternion(const Eigen::Quaterniond& q);

}  // namespace vdt::dynamics
