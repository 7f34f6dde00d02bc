#include "vdt/twin/command_check.hpp"

#include <cmath>
#include <sstream>

namespace vdt::twin {
namespace {

bool finite(const msg::Vector3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::optional<std::string> check_point(const msg::Vector3& p, const Envelope& e, const std::string& what) {
  if (!finite(p)) return what + " is not finite";
  if (-p.z() > e.max_altitude_m) return what + " altitude " + fmt(-p.z()) + " m exceeds " + fmt(e.max_altitude_m) + " m";
  const double d = std::hypot(p.x(), p.y());
  if (d > e.max_distance_m) return what + " is " + fmt(d) + " m from the origin, beyond " + fmt(e.max_distance_m) + " m";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> check_command(const msg::OperatorCommand& c, const Envelope& e) {
  if (std::string(msg::reflect::enum_name(c.kind())).empty()) return "unknown command kind " + std::to_string(c.kind());
  if (std::string(msg::reflect::enum_name(c.yaw_mode())).empty()) return "unknown yaw mode " + std::to_string(c.yaw_mode());
  for (double v : {c.yaw_rad(), c.yaw_rate_radps(), c.speed_mps(), c.takeoff_altitude_m()})
    if (!std::isfinite(v)) return "a number is not finite (yaw, yaw rate, speed or takeoff altitude)";
  if (std::abs(c.yaw_rate_radps()) > e.max_yaw_rate_radps)
    return "yaw rate " + fmt(c.yaw_rate_radps()) + " rad/s exceeds " + fmt(e.max_yaw_rate_radps);
  if (c.speed_mps() < 0 || c.speed_mps() > e.max_speed_mps) return "speed " + fmt(c.speed_mps()) + " m/s outside [0, " + fmt(e.max_speed_mps) + "]";
  switch (c.kind()) {
    case msg::COMMAND_KIND_VELOCITY: {
      const auto& v = c.velocity_ned_mps();
      if (!finite(v)) return "velocity is not finite";
      const double speed = std::sqrt(v.x() * v.x() + v.y() * v.y() + v.z() * v.z());
      if (speed > e.max_speed_mps) return "velocity " + fmt(speed) + " m/s exceeds the envelope's " + fmt(e.max_speed_mps);
      if (std::abs(v.z()) > e.max_climb_mps) return "vertical speed " + fmt(v.z()) + " m/s exceeds " + fmt(e.max_climb_mps);
      break;
    }
    case msg::COMMAND_KIND_POSITION:
      if (auto r = check_point(c.position_ned_m(), e, "position")) return r;
      break;
    case msg::COMMAND_KIND_WAYPOINTS:
      if (c.waypoints_ned_m().empty()) return "a waypoint command needs at least one waypoint";
      for (size_t i = 0; i < c.waypoints_ned_m().size(); ++i)
        if (auto r = check_point(c.waypoints_ned_m()[i], e, "waypoint " + std::to_string(i))) return r;
      break;
    case msg::COMMAND_KIND_TAKEOFF:
      if (c.takeoff_altitude_m() < 1.0 || c.takeoff_altitude_m() > e.max_altitude_m)
        return "takeoff altitude " + fmt(c.takeoff_altitude_m()) + " m outside [1, " + fmt(e.max_altitude_m) + "]";
      break;
    default:
      break;
  }
  return std::nullopt;
}

}  // namespace vdt::twin
