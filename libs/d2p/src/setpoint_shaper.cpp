#include "vdt/d2p/setpoint_shaper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vdt::d2p {
namespace {

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// The float nearest to x that is not above it: a limit must not grow when it goes on the wire as float.
float float_at_most(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

// Float rounding can push a vector that was scaled exactly to its limit a hair above it; step each component
// one ulp toward zero until the float vector is within the limit again (a few steps at most).
Eigen::Vector2f to_float_within(const Eigen::Vector2d& v, double limit) {
  Eigen::Vector2f f = v.cast<float>();
  for (int i = 0; i < 8 && f.cast<double>().norm() > limit; ++i) {
    for (int k = 0; k < 2; ++k) f[k] = std::nextafter(f[k], 0.0F);
  }
  return f;
}

// v scaled down to norm `limit` if above it.
Eigen::Vector2d limit_norm(const Eigen::Vector2d& v, double limit, bool& clamped) {
  const double n = v.norm();
  if (n <= limit) return v;
  clamped = true;
  return v * (limit / n);
}

double limit_range(double v, double lo, double hi, bool& clamped) {
  if (v < lo) {
    clamped = true;
    return lo;
  }
  if (v > hi) {
    clamped = true;
    return hi;
  }
  return v;
}

void require_positive(const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    std::ostringstream s;
    s << "firmware limit " << name << " = " << v << ": must be finite and > 0";
    throw D2pError(s.str());
  }
}

}  // namespace

void FirmwareLimits::validate() const {
  require_positive("max_horizontal_speed_mps", max_horizontal_speed_mps);
  require_positive("max_up_speed_mps", max_up_speed_mps);
  require_positive("max_down_speed_mps", max_down_speed_mps);
  require_positive("max_horizontal_lead_m", max_horizontal_lead_m);
  require_positive("max_up_lead_m", max_up_lead_m);
  require_positive("max_down_lead_m", max_down_lead_m);
}

void check_type_mask(std::uint16_t mask) {
  if (mask != masks::position_velocity_yaw && mask != masks::velocity_yaw && mask != masks::position_yaw) {
    std::ostringstream s;
    s << "type_mask 0x" << std::hex << mask
      << ": only 0x09C0 (position + velocity + yaw), 0x09C7 (velocity + yaw) and 0x09F8 (position + yaw) are sent";
    throw D2pError(s.str());
  }
}

bool uses_position(std::uint16_t mask) { return (mask & mavlink::typemask::position_ignore) == 0; }
bool uses_velocity(std::uint16_t mask) { return (mask & mavlink::typemask::velocity_ignore) == 0; }

SetpointShaper::SetpointShaper(FirmwareLimits limits, std::uint16_t type_mask)
    : limits_(limits), type_mask_(type_mask) {
  limits_.validate();
  check_type_mask(type_mask_);
}

ShapeResult SetpointShaper::shape(const TwinSample& twin, const Eigen::Vector3d& offset,
                                  const std::optional<Eigen::Vector3d>& aircraft_position) const {
  ShapeResult r;
  if (!finite(twin.position_ned_m) || !finite(twin.velocity_ned_mps) || !std::isfinite(twin.yaw_rad)) {
    r.refusal = ShapeRefusal::non_finite_twin;
    return r;
  }
  if (!finite(offset)) {
    r.refusal = ShapeRefusal::non_finite_offset;
    return r;
  }
  const bool want_position = uses_position(type_mask_);
  if (want_position && (!aircraft_position || !finite(*aircraft_position))) {
    r.refusal = ShapeRefusal::aircraft_position_unknown;
    return r;
  }

  Setpoint sp;
  sp.type_mask = type_mask_;
  sp.twin_stamp_ns = twin.stamp_ns;
  sp.yaw_rad = static_cast<float>(wrap_pi(twin.yaw_rad));
  bool clamped = false;

  if (uses_velocity(type_mask_)) {
    const Eigen::Vector3d& v = twin.velocity_ned_mps;
    const Eigen::Vector2d vxy = limit_norm(v.head<2>(), limits_.max_horizontal_speed_mps, clamped);
    const Eigen::Vector2f fxy = to_float_within(vxy, limits_.max_horizontal_speed_mps);
    // NED: up is negative z.
    const double vz = limit_range(v.z(), -limits_.max_up_speed_mps, limits_.max_down_speed_mps, clamped);
    float fz = static_cast<float>(vz);
    fz = std::clamp(fz, -float_at_most(limits_.max_up_speed_mps), float_at_most(limits_.max_down_speed_mps));
    sp.velocity_ned_mps = {fxy.x(), fxy.y(), fz};
  }

  if (want_position) {
    const Eigen::Vector3d& a = *aircraft_position;
    const Eigen::Vector3d lead = twin.position_ned_m + offset - a;
    const Eigen::Vector2d lxy = limit_norm(lead.head<2>(), limits_.max_horizontal_lead_m, clamped);
    const double lz = limit_range(lead.z(), -limits_.max_up_lead_m, limits_.max_down_lead_m, clamped);
    Eigen::Vector3f p = (a + Eigen::Vector3d(lxy.x(), lxy.y(), lz)).cast<float>();
    // The lead as it will be flown is measured from the float setpoint; pull each component one ulp toward
    // the aircraft until float rounding no longer puts it beyond the limit.
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d real = p.cast<double>() - a;
      const bool xy_over = real.head<2>().norm() > limits_.max_horizontal_lead_m;
      const bool z_over = real.z() < -limits_.max_up_lead_m || real.z() > limits_.max_down_lead_m;
      if (!xy_over && !z_over) break;
      for (int k = 0; k < 3; ++k) {
        if (k < 2 ? !xy_over : !z_over) continue;
        p[k] = std::nextafter(p[k], static_cast<float>(a[k]));
      }
    }
    sp.position_ned_m = p;
  }
  sp.clamped = clamped;
  r.setpoint = sp;
  return r;
}

mavlink::SetPositionTargetLocalNed to_mavlink(const Setpoint& sp, std::uint32_t time_boot_ms,
                                              std::uint8_t target_system, std::uint8_t target_component) {
  mavlink::SetPositionTargetLocalNed m;
  m.time_boot_ms = time_boot_ms;
  m.target_system = target_system;
  m.target_component = target_component;
  m.coordinate_frame = static_cast<mavlink::MavFrame>(sp.coordinate_frame);
  m.type_mask = sp.type_mask;
  m.x = sp.position_ned_m.x();
  m.y = sp.position_ned_m.y();
  m.z = sp.position_ned_m.z();
  m.vx = sp.velocity_ned_mps.x();
  m.vy = sp.velocity_ned_mps.y();
  m.vz = sp.velocity_ned_mps.z();
  m.yaw = sp.yaw_rad;
  return m;
}

}  // namespace vdt::d2p
