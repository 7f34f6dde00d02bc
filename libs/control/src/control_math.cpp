#include "vdt/control/control_math.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vdt::control {

Eigen::Vector2d constrain_xy(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1, double max) {
  if ((v0 + v1).norm() <= max) return v0 + v1;
  if (v0.norm() >= max) return v0.norm() > 0.0 ? Eigen::Vector2d(v0.normalized() * max) : v0;
  // |v0 + s v1|^2 = max^2, the positive root (v0 is inside the circle so one root is in (0, 1)).
  const double a = v1.squaredNorm();
  const double b = 2.0 * v0.dot(v1);
  const double c = v0.squaredNorm() - max * max;
  const double s = (-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c))) / (2.0 * a);
  return v0 + std::clamp(s, 0.0, 1.0) * v1;
}

Eigen::Vector3d limit_tilt(const Eigen::Vector3d& body_z, const Eigen::Vector3d& reference, double tilt_max) {
  const double dot = std::clamp(body_z.dot(reference), -1.0, 1.0);
  const double angle = std::acos(dot);
  if (angle <= tilt_max) return body_z;
  Eigen::Vector3d rejection = body_z - dot * reference;
  if (rejection.squaredNorm() < 1e-12) rejection = Eigen::Vector3d::UnitX() - reference.x() * reference;
  return std::cos(tilt_max) * reference + std::sin(tilt_max) * rejection.normalized();
}

Eigen::Quaterniond bodyz_to_attitude(const Eigen::Vector3d& body_z_in, double yaw) {
  const Eigen::Vector3d body_z = body_z_in.normalized();
  const Eigen::Vector3d y_c(-std::sin(yaw), std::cos(yaw), 0.0);
  Eigen::Vector3d body_x = y_c.cross(body_z);
  if (body_z.z() < 0.0) body_x = -body_x;  // upside down: keep the nose toward yaw
  if (std::fabs(body_z.z()) < 1e-6) body_x = Eigen::Vector3d::UnitZ();
  body_x.normalize();
  const Eigen::Vector3d body_y = body_z.cross(body_x);
  Eigen::Matrix3d r;
  r.col(0) = body_x;
  r.col(1) = body_y;
  r.col(2) = body_z;
  return Eigen::Quaterniond(r).normalized();
}

double wrap_pi(double angle) {
  return std::remainder(angle, 2.0 * std::numbers::pi);
}

double lowpass_alpha(double dt, double cutoff_hz) {
  if (cutoff_hz <= 0.0) return 1.0;
  return dt / (dt + 1.0 / (2.0 * std::numbers::pi * cutoff_hz));
}

}  // namespace vdt::control
