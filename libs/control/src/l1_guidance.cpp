#include "vdt/control/l1_guidance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vdt/control/param_table.hpp"

namespace vdt::control {

namespace {
constexpr double kG = 9.80665;
double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}
}  // namespace

const ParamSet<L1Params>& L1Params::table() {
  using P = L1Params;
  using units::si;
  static const ParamSet<P> set{
      "fixed_wing.l1",
      "L1 lateral guidance: roll setpoint toward a point one L1 distance ahead.",
      {
          {"period_s", &P::period_s, si("s"), 1.0, 100.0, "FW_L1_PERIOD"},
          {"damping", &P::damping, si("-"), 0.1, 2.0, "FW_L1_DAMPING"},
          {"roll_max_deg", &P::roll_max_rad, units::kDeg, 0.0, 70.0, "FW_R_LIM: bank limit"},
      }};
  return set;
}

void L1Params::validate() const {
  check_params(table(), *this, std::string(table().path));
}

L1Guidance::L1Guidance(const L1Params& p) : p_(p) { p_.validate(); }

double L1Guidance::l1_distance(double ground_speed) const {
  return p_.damping * p_.period_s * std::max(ground_speed, 1.0) / std::numbers::pi;
}

double L1Guidance::roll_for(double lateral_acc) const {
  return std::clamp(std::atan(lateral_acc / kG), -p_.roll_max_rad, p_.roll_max_rad);
}

L1Output L1Guidance::follow_line(const Eigen::Vector2d& origin, double course, const Eigen::Vector2d& pos,
                                 const Eigen::Vector2d& vel) const {
  const Eigen::Vector2d dir(std::cos(course), std::sin(course));
  const Eigen::Vector2d rel = pos - origin;
  L1Output out;
  out.cross_track_m = dir.x() * rel.y() - dir.y() * rel.x();
  const double speed = std::max(vel.norm(), 1.0);
  const Eigen::Vector2d v = vel.norm() > 1.0 ? vel : Eigen::Vector2d(dir * speed);
  const double l1 = l1_distance(speed);
  // Reference point on the line, L1 ahead of the vehicle (closer when far off the line).
  const double xt = std::clamp(out.cross_track_m, -l1, l1);
  const double along = std::sqrt(std::max(0.0, l1 * l1 - xt * xt));
  const Eigen::Vector2d ref = origin + dir * (dir.dot(rel) + along);
  const Eigen::Vector2d to_ref = ref - pos;
  const double cross = v.x() * to_ref.y() - v.y() * to_ref.x();
  const double eta = std::atan2(cross, v.dot(to_ref));
  const double k = 4.0 * p_.damping * p_.damping;
  out.lateral_acc_mps2 = k * speed * speed / l1 * std::sin(std::clamp(eta, -std::numbers::pi / 2, std::numbers::pi / 2));
  out.roll_rad = roll_for(out.lateral_acc_mps2);
  return out;
}

L1Output L1Guidance::loiter(const Eigen::Vector2d& center, double radius, LoiterDirection direction,
                            const Eigen::Vector2d& pos, const Eigen::Vector2d& vel) const {
  const double dir = static_cast<double>(static_cast<int>(direction));
  const double speed = std::max(vel.norm(), 1.0);
  const double l1 = l1_distance(speed);
  const double omega = 2.0 * std::numbers::pi / p_.period_s;
  const double k_crosstrack = omega * omega;
  const double k_velocity = 2.0 * p_.damping * omega;
  const double k_l1 = 4.0 * p_.damping * p_.damping;
  const Eigen::Vector2d rel = pos - center;
  // At the centre any radial direction will do: take the one the aircraft is flying.
  const Eigen::Vector2d unit = rel.norm() > 1e-6   ? Eigen::Vector2d(rel.normalized())
                               : vel.norm() > 1e-6 ? Eigen::Vector2d(vel.normalized())
                                                   : Eigen::Vector2d::UnitX();
  // Capture: L1 toward the centre.
  const double xtrack_vel_center = cross2(unit, vel);
  const double ltrack_vel_center = -vel.dot(unit);
  const double eta = std::clamp(std::atan2(xtrack_vel_center, ltrack_vel_center), -std::numbers::pi / 2,
                                std::numbers::pi / 2);
  const double acc_center = k_l1 * speed * speed / l1 * std::sin(eta);
  // On the circle: PD on the radial error and velocity plus the centripetal acceleration of the circle.
  const double xtrack_vel_circle = -ltrack_vel_center;
  const double xtrack_err_circle = rel.norm() - radius;
  double acc_pd = xtrack_err_circle * k_crosstrack + xtrack_vel_circle * k_velocity;
  const double tangent_vel = xtrack_vel_center * dir;
  if (tangent_vel < 0.0) acc_pd = std::max(acc_pd, 0.0);  // never let the PD turn the wrong way round
  const double acc_centripetal =
      tangent_vel * tangent_vel / std::max(0.5 * radius, radius + xtrack_err_circle);
  const double acc_circle = dir * (acc_pd + acc_centripetal);
  L1Output out;
  out.cross_track_m = xtrack_err_circle;
  // Outside the circle the capture law flies toward it until the circle law asks for the tighter turn.
  const bool capture = xtrack_err_circle > 0.0 &&
                       ((dir > 0.0 && acc_center < acc_circle) || (dir < 0.0 && acc_center > acc_circle));
  out.circle_mode = !capture;
  out.lateral_acc_mps2 = capture ? acc_center : acc_circle;
  out.roll_rad = roll_for(out.lateral_acc_mps2);
  return out;
}

}  // namespace vdt::control
