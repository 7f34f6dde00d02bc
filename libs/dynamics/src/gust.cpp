#include "vdt/dynamics/gust.hpp"

#include <cmath>
#include <numbers>

#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {

void DiscreteGust::validate() const {
  require(std::isfinite(start_time), "DiscreteGust", "start_time [s]", start_time, "must be finite");
  require(std::isfinite(ramp_time) && ramp_time > 0.0, "DiscreteGust", "ramp_time [s]", ramp_time,
          "must be finite and > 0");
  require(!std::isnan(hold_time) && hold_time >= 0.0, "DiscreteGust", "hold_time [s]", hold_time,
          "must be >= 0");
  require(amplitude_ned.allFinite(), "DiscreteGust", "amplitude_ned norm [m/s]", amplitude_ned.norm(),
          "must be finite");
}

Eigen::Vector3d DiscreteGust::velocity_ned(double t) const {
  const double tau = t - start_time;
  if (tau <= 0.0) return Eigen::Vector3d::Zero();
  double shape = 1.0;
  if (tau < ramp_time) {
    shape = 0.5 * (1.0 - std::cos(std::numbers::pi * tau / ramp_time));
  } else if (tau > ramp_time + hold_time) {
    const double fall = tau - ramp_time - hold_time;
    if (fall >= ramp_time) return Eigen::Vector3d::Zero();
    shape = 0.5 * (1.0 + std::cos(std::numbers::pi * fall / ramp_time));
  }
  return shape * amplitude_ned;
}

}  // namespace vdt::dynamics
