#include "vdt/control/l1_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vdt/control/errors.hpp"

namespace vdt::control {

void L1Params::validate() const {
  require_in("fixed_wing.l1.period_s", period_s, 1.0, 100.0);
  require_in("fixed_wing.l1.damping", damping, 0.1, 2.0);
  require_in("fixed_wing.l1.roll_max_deg", roll_max_rad, 0.0, 1.2);
}

L1Guidance::L1Guidance(const L1Params& p) : p_(p) { p_.validate(); }

L1Output L1Guidance::follow_line(const Eigen::Vector2d& origin, double course, const Eigen::Vector2d& pos,
                                 const Eigen::Vector2d& vel) const {
  const Eigen::Vector2d dir(std::cos(course), std::sin(course));
  const Eigen::Vector2d rel = pos - origin;
  L1Output out;
  out.cross_track_m = dir.x() * rel.y() - dir.y() * rel.x();
  const double speed = std::max(vel.norm(), 1.0);
  const Eigen::Vector2d v = vel.norm() > 1.0 ? vel : Eigen::Vector2d(dir * speed);
  const double l1 = p_.damping * p_.period_s * speed / std::numbers::pi;
  // Reference point on the line, L1 ahead of the vehicle (closer when far off the line).
  const double xt = std::clamp(out.cross_track_m, -l1, l1);
  const double along = std::sqrt(std::max(0.0, l1 * l1 - xt * xt));
  const Eigen::Vector2d ref = origin + dir * (dir.dot(rel) + along);
  const Eigen::Vector2d to_ref = ref - pos;
  const double cross = v.x() * to_ref.y() - v.y() * to_ref.x();
  const double eta = std::atan2(cross, v.dot(to_ref));
  const double k = 4.0 * p_.damping * p_.damping;
  out.lateral_acc_mps2 = k * speed * speed / l1 * std::sin(std::clamp(eta, -std::numbers::pi / 2, std::numbers::pi / 2));
  out.roll_rad = std::clamp(std::atan(out.lateral_acc_mps2 / 9.80665), -p_.roll_max_rad, p_.roll_max_rad);
  return out;
}

}  // namespace vdt::control
