#include "vdt/control/fw_navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vdt/control/control_math.hpp"
#include "vdt/control/errors.hpp"
#include "vdt/control/param_table.hpp"

namespace vdt::control {

namespace {
constexpr double kG = 9.80665;
constexpr std::size_t kNoLeg = std::numeric_limits<std::size_t>::max();
double finite_or(double v, double fallback) {
  return std::isfinite(v) ? v : fallback;
}
}  // namespace

const ParamSet<FwNavigationParams>& FwNavigationParams::table() {
  using P = FwNavigationParams;
  using units::si;
  static const ParamSet<P> set{
      "fixed_wing.navigation",
      "Fixed-wing mode guidance: loiter circles, velocity-mode course locking, position targets.",
      {
          {"loiter_radius_m", &P::loiter_radius_m, si("m"), 10.0, 5000.0,
           "NAV_LOITER_RAD: 25 m/s on 150 m needs 23 deg of bank"},
          {"velocity_deadband_mps", &P::velocity_deadband_mps, si("m/s"), 0.0, 10.0,
           "a slower horizontal velocity command keeps the course at trim airspeed"},
          {"target_change_m", &P::target_change_m, si("m"), 0.01, 1000.0,
           "a position target moved further than this is a new line"},
          {"course_lock_deg", &P::course_lock_rad, units::kDeg, 0.0, 45.0,
           "velocity mode locks the line once the ground course is this close to the command"},
      },
      {choice("loiter_direction", &P::loiter_direction,
              {{"clockwise", LoiterDirection::kClockwise},
               {"counter-clockwise", LoiterDirection::kCounterClockwise}},
              "loiter direction seen from above")}};
  return set;
}

void FwNavigationParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

FwNavigator::FwNavigator(const FwNavigationParams& p, const TecsParams& tecs, const L1Params& l1)
    : p_(p), tecs_(tecs), l1_(l1) {
  p_.validate();
  tecs_.validate();
}

double FwNavigator::airspeed_or_trim(double v) const {
  return std::isfinite(v) ? std::clamp(v, tecs_.airspeed_min_mps, tecs_.airspeed_max_mps)
                          : tecs_.airspeed_trim_mps;
}

void FwNavigator::enter(const VehicleState& s, double course_rad, double altitude_m) {
  anchor_ = s.position_ned.head<2>();
  anchor_altitude_ = finite_or(altitude_m, -s.position_ned.z());
  line_origin_ = anchor_;
  course_ = wrap_pi(course_rad);
  altitude_sp_ = anchor_altitude_;
  commanded_course_valid_ = false;
  turning_ = false;
  target_valid_ = false;
  target_reached_ = false;
  leg_origin_ = anchor_;
  leg_index_ = kNoLeg;
}

FwSetpoint FwNavigator::line(const Eigen::Vector2d& origin, double course, double altitude,
                             double airspeed) const {
  FwSetpoint sp;
  sp.kind = FwPathKind::kLine;
  sp.point = origin;
  sp.course_rad = course;
  sp.altitude_m = altitude;
  sp.airspeed_mps = airspeed;
  return sp;
}

FwSetpoint FwNavigator::loiter_at(const Eigen::Vector2d& center, double altitude, double airspeed) const {
  FwSetpoint sp;
  sp.kind = FwPathKind::kLoiter;
  sp.point = center;
  sp.radius_m = p_.loiter_radius_m;
  sp.direction = p_.loiter_direction;
  sp.altitude_m = altitude;
  sp.airspeed_mps = airspeed;
  return sp;
}

FwSetpoint FwNavigator::locked_line() const {
  return line(line_origin_, course_, altitude_sp_, tecs_.airspeed_trim_mps);
}

FwSetpoint FwNavigator::hold() const {
  return loiter_at(anchor_, anchor_altitude_, tecs_.airspeed_trim_mps);
}

FwSetpoint FwNavigator::velocity(const Eigen::Vector3d& v, double yaw_rate, const VehicleState& s,
                                 double dt) {
  const Eigen::Vector2d vh(finite_or(v.x(), 0.0), finite_or(v.y(), 0.0));
  const Eigen::Vector2d pos = s.position_ned.head<2>();
  double airspeed = tecs_.airspeed_trim_mps;
  bool relock = false;
  if (vh.norm() >= std::max(p_.velocity_deadband_mps, 1e-6)) {
    airspeed = airspeed_or_trim(vh.norm());
    const double commanded = std::atan2(vh.y(), vh.x());
    // Only a new direction sets the course: a repeated command must not undo what a yaw rate has turned.
    if (!commanded_course_valid_ || std::fabs(wrap_pi(commanded - commanded_course_)) > 1e-3) {
      commanded_course_ = commanded;
      commanded_course_valid_ = true;
      course_ = commanded;
      relock = true;
    }
  } else {
    commanded_course_valid_ = false;
  }
  if (std::isfinite(yaw_rate) && yaw_rate != 0.0) {
    // No faster than the roll limit can turn at this speed: a course running ahead of the aircraft is no
    // path.
    const double rate_max =
        kG * std::tan(l1_.params().roll_max_rad) / std::max(s.airspeed(), tecs_.airspeed_min_mps);
    course_ = wrap_pi(course_ + std::clamp(yaw_rate, -rate_max, rate_max) * dt);
    relock = true;
  }
  if (relock) turning_ = true;
  if (turning_) {
    // Until the turn is flown the line goes through the aircraft (L1 then steers the course error alone):
    // a line locked at the start of a 90 deg turn would leave the aircraft a turn radius beside it.
    line_origin_ = pos;
    const bool moving = s.velocity_ned.head<2>().norm() > 1.0;
    const double error = moving ? wrap_pi(course_ - std::atan2(s.velocity_ned.y(), s.velocity_ned.x())) : 0.0;
    if (std::fabs(error) < p_.course_lock_rad) turning_ = false;
  }

  const double h = -s.position_ned.z();
  const double climb = std::clamp(-finite_or(v.z(), 0.0), -tecs_.sink_max_mps, tecs_.climb_max_mps);
  altitude_sp_ += climb * dt;
  // The setpoint leads the aircraft by at most what the TECS altitude gain turns into its full climb or sink
  // rate: an aircraft that cannot follow (thrust limit) must not be left chasing a setpoint far away.
  const double gain = std::max(tecs_.altitude_gain, 1e-3);
  altitude_sp_ = std::clamp(altitude_sp_, h - tecs_.sink_max_mps / gain, h + tecs_.climb_max_mps / gain);
  FwSetpoint sp = line(line_origin_, course_, altitude_sp_, airspeed);
  sp.climb_rate_mps = climb;
  return sp;
}

FwSetpoint FwNavigator::fly_to(const Eigen::Vector3d& target_in, double airspeed, const VehicleState& s) {
  if (!std::isfinite(target_in.x()) || !std::isfinite(target_in.y())) {
    throw CommandError("fixed-wing position", "the target needs finite north and east components");
  }
  const Eigen::Vector3d target(target_in.x(), target_in.y(), finite_or(target_in.z(), -anchor_altitude_));
  const Eigen::Vector2d pos = s.position_ned.head<2>();
  if (!target_valid_ || (target - target_).norm() > p_.target_change_m) {
    target_ = target;
    target_valid_ = true;
    leg_origin_ = pos;
    target_reached_ = false;
  }
  const Eigen::Vector2d to_target = target_.head<2>() - pos;
  if (to_target.norm() < acceptance_radius(s.velocity_ned.head<2>().norm())) target_reached_ = true;
  const Eigen::Vector2d leg = target_.head<2>() - leg_origin_;
  if (target_reached_ || leg.norm() < 1e-3)
    return loiter_at(target_.head<2>(), -target_.z(), airspeed_or_trim(airspeed));
  return line(leg_origin_, std::atan2(leg.y(), leg.x()), -target_.z(), airspeed_or_trim(airspeed));
}

FwSetpoint FwNavigator::waypoints(const std::vector<Eigen::Vector3d>& w, std::size_t& index, double airspeed,
                                  const VehicleState& s) {
  if (w.empty()) throw CommandError("fixed-wing waypoints", "at least one waypoint is needed");
  index = std::min(index, w.size() - 1);
  if (leg_index_ == kNoLeg) leg_index_ = index;  // first leg after entry: from where the aircraft is
  const Eigen::Vector2d pos = s.position_ned.head<2>();
  const double accept = acceptance_radius(s.velocity_ned.head<2>().norm());
  while (index + 1 < w.size() && (w[index].head<2>() - pos).norm() < accept) {
    leg_origin_ = w[index].head<2>();
    ++index;
    leg_index_ = index;
  }
  const Eigen::Vector3d& target = w[index];
  if (index + 1 == w.size() && (target.head<2>() - pos).norm() < accept) target_reached_ = true;
  const Eigen::Vector2d leg = target.head<2>() - leg_origin_;
  if (target_reached_ || leg.norm() < 1e-3)
    return loiter_at(target.head<2>(), -target.z(), airspeed_or_trim(airspeed));
  return line(leg_origin_, std::atan2(leg.y(), leg.x()), -target.z(), airspeed_or_trim(airspeed));
}

}  // namespace vdt::control
