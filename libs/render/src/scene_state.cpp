#include "vdt/render/scene_state.hpp"

#include <cmath>

namespace vdt::render {

void Trail::add(const Eigen::Vector3d& p) {
  if (!p.allFinite()) return;
  if (!points_.empty() && (points_.back() - p).norm() < spacing_m_) return;
  points_.push_back(p);
  while (points_.size() > max_) points_.pop_front();
}

EulerAngles euler_of(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  EulerAngles e;
  // ZYX (yaw, pitch, roll) of a body-to-NED rotation.
  e.roll = std::atan2(2.0 * (q.w() * q.x() + q.y() * q.z()), 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  e.pitch = std::asin(std::clamp(2.0 * (q.w() * q.y() - q.z() * q.x()), -1.0, 1.0));
  e.yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  return e;
}

}  // namespace vdt::render
