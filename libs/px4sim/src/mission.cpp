#include "vdt/px4sim/mission.hpp"

#include <cmath>
#include <numbers>

namespace vdt::px4sim {

namespace ml = vdt::mavlink;

namespace {
constexpr double kEarthRadius = 6378137.0;  // WGS-84 equatorial, as GLOBAL_POSITION_INT
constexpr double kRadPerE7 = std::numbers::pi / 180.0 * 1e-7;
}  // namespace

ml::MavMissionResult mission_item_problem(const ml::MissionItemInt& item) {
  using ml::MavFrame;
  using ml::MavMissionResult;
  const auto cmd = static_cast<ml::MavCmd>(item.command);
  const bool nav = cmd == ml::MavCmd::nav_waypoint || cmd == ml::MavCmd::nav_takeoff ||
                   cmd == ml::MavCmd::nav_land || cmd == ml::MavCmd::nav_return_to_launch;
  if (!nav) return MavMissionResult::unsupported;
  if (cmd != ml::MavCmd::nav_return_to_launch) {
    const bool global = item.frame == MavFrame::global || item.frame == MavFrame::global_int ||
                        item.frame == MavFrame::global_relative_alt ||
                        item.frame == MavFrame::global_relative_alt_int;
    if (!global) return MavMissionResult::unsupported_frame;
    if (item.x < -900000000 || item.x > 900000000) return MavMissionResult::invalid_param5_x;
    if (item.y < -1800000000 || item.y > 1800000000) return MavMissionResult::invalid_param6_y;
    if (!std::isfinite(item.z)) return MavMissionResult::invalid_param7;
  }
  if (cmd == ml::MavCmd::nav_waypoint) {
    if (!std::isfinite(item.param1) || item.param1 < 0.0F || item.param1 > 3600.0F) {
      return MavMissionResult::invalid_param1;  // hold time
    }
    if (!std::isfinite(item.param2) || item.param2 < 0.0F) return MavMissionResult::invalid_param2;
  }
  return MavMissionResult::accepted;
}

Eigen::Vector2d local_from_global(const Px4Params& p, std::int32_t lat_e7, std::int32_t lon_e7) {
  const double lat = lat_e7 * kRadPerE7, lon = lon_e7 * kRadPerE7;
  return {(lat - p.home_lat_rad) * kEarthRadius, (lon - p.home_lon_rad) * kEarthRadius * std::cos(p.home_lat_rad)};
}

Eigen::Vector2d global_from_local(const Px4Params& p, const Eigen::Vector2d& ne) {
  const double lat = p.home_lat_rad + ne.x() / kEarthRadius;
  const double lon = p.home_lon_rad + ne.y() / (kEarthRadius * std::cos(p.home_lat_rad));
  return {lat / kRadPerE7, lon / kRadPerE7};
}

Eigen::Vector3d mission_target(const Px4Params& p, const ml::MissionItemInt& item, const Eigen::Vector3d& home,
                               const Eigen::Vector3d& here) {
  using ml::MavFrame;
  const Eigen::Vector2d ne = item.x == 0 && item.y == 0 ? Eigen::Vector2d(here.head<2>())
                                                         : local_from_global(p, item.x, item.y);
  const bool relative = item.frame == MavFrame::global_relative_alt || item.frame == MavFrame::global_relative_alt_int;
  const double z = relative ? home.z() - double{item.z} : p.home_alt_m - double{item.z};
  return {ne.x(), ne.y(), z};
}

}  // namespace vdt::px4sim
