#include "heading_series.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace vdt::cli {

double heading_deg(const msg::Quaternion& q) {
  const double yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  return yaw * 180.0 / std::numbers::pi;
}

std::vector<double> unwrap_degrees(std::span<const double> headings_deg, double reference_deg) {
  std::vector<double> out;
  out.reserve(headings_deg.size());
  double previous = reference_deg;
  for (const double h : headings_deg) {
    if (!std::isfinite(h)) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    // remainder() gives the step to h from the previous heading within [-180, 180].
    previous += std::remainder(h - previous, 360.0);
    out.push_back(previous);
  }
  return out;
}

}  // namespace vdt::cli
