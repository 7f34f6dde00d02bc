#include "vdt/px4sim/setpoint.hpp"

#include <cmath>

namespace vdt::px4sim {

namespace tm = mavlink::typemask;
using control::kNaN;

std::string_view name(SetpointReject r) noexcept {
  switch (r) {
    case SetpointReject::kNone: return "none";
    case SetpointReject::kFrame: return "unsupported frame";
    case SetpointReject::kNothingUsable: return "no position, velocity or acceleration";
    case SetpointReject::kForceWithAcceleration: return "FORCE_SET with acceleration";
  }
  return "?";
}

namespace {
double use(std::uint16_t mask, std::uint16_t bit, float v) { return (mask & bit) != 0 ? kNaN : double{v}; }
}  // namespace

DecodedSetpoint decode_setpoint(const mavlink::SetPositionTargetLocalNed& m, double vehicle_yaw_rad) {
  DecodedSetpoint out;
  const bool body = m.coordinate_frame == mavlink::MavFrame::body_ned;
  if (m.coordinate_frame != mavlink::MavFrame::local_ned && !body) {
    out.reject = SetpointReject::kFrame;
    return out;
  }
  const std::uint16_t k = m.type_mask;
  control::OffboardSetpoint s;
  s.position_ned = {use(k, tm::x_ignore, m.x), use(k, tm::y_ignore, m.y), use(k, tm::z_ignore, m.z)};
  s.velocity_ned = {use(k, tm::vx_ignore, m.vx), use(k, tm::vy_ignore, m.vy), use(k, tm::vz_ignore, m.vz)};
  s.acceleration_ned = {use(k, tm::ax_ignore, m.afx), use(k, tm::ay_ignore, m.afy), use(k, tm::az_ignore, m.afz)};
  s.yaw_rad = use(k, tm::yaw_ignore, m.yaw);
  s.yaw_rate_rad_s = use(k, tm::yaw_rate_ignore, m.yaw_rate);
  if (body) {
    // Body frame without roll and pitch: a position there means nothing to PX4; vectors turn with yaw.
    s.position_ned.setConstant(kNaN);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(vehicle_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.velocity_ned = r * s.velocity_ned;  // NaN stays NaN in the affected components
    s.acceleration_ned = r * s.acceleration_ned;
  }
  if (s.has_acceleration() && (k & tm::force_set) != 0) {
    out.reject = SetpointReject::kForceWithAcceleration;
    return out;
  }
  if (!s.has_position() && !s.has_velocity() && !s.has_acceleration()) {
    out.reject = SetpointReject::kNothingUsable;
    return out;
  }
  out.setpoint = s;
  return out;
}

control::OffboardSetpoint limit_speed(control::OffboardSetpoint s, const Px4Params& p) {
  Eigen::Vector3d& v = s.velocity_ned;
  const double vx = std::isfinite(v.x()) ? v.x() : 0.0;
  const double vy = std::isfinite(v.y()) ? v.y() : 0.0;
  const double h = std::hypot(vx, vy);
  if (h > p.xy_vel_max_mps) {
    const double k = p.xy_vel_max_mps / h;
    if (std::isfinite(v.x())) v.x() *= k;
    if (std::isfinite(v.y())) v.y() *= k;
  }
  if (std::isfinite(v.z())) v.z() = std::clamp(v.z(), -p.z_vel_max_up_mps, p.z_vel_max_down_mps);
  return s;
}

bool points_up(const control::OffboardSetpoint& s, double z_ned) {
  return (std::isfinite(s.position_ned.z()) && s.position_ned.z() < z_ned) ||
         (std::isfinite(s.velocity_ned.z()) && s.velocity_ned.z() < 0.0) ||
         (std::isfinite(s.acceleration_ned.z()) && s.acceleration_ned.z() < 0.0);
}

}  // namespace vdt::px4sim
