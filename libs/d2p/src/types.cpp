#include "vdt/d2p/types.hpp"

#include <cmath>
#include <numbers>

namespace vdt::d2p {

std::string to_string(EngagementState s) {
  switch (s) {
    case EngagementState::disengaged: return "disengaged";
    case EngagementState::streaming: return "streaming";
    case EngagementState::switching_offboard: return "switching_offboard";
    case EngagementState::arming: return "arming";
    case EngagementState::taking_off: return "taking_off";
    case EngagementState::engaged: return "engaged";
    case EngagementState::holding: return "holding";
    case EngagementState::disengaging: return "disengaging";
  }
  return "unknown";
}

double wrap_pi(double a) {
  if (!std::isfinite(a)) return a;
  a = std::remainder(a, 2.0 * std::numbers::pi);  // [-pi, pi]
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

double yaw_of(const Eigen::Quaterniond& q) {
  // ZYX Euler yaw of a body-to-NED rotation.
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

}  // namespace vdt::d2p
