#include "vdt/dynamics/wind.hpp"

#include <cmath>

#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {

WindField::WindField(WindOptions options) : options_(std::move(options)) {
  require(options_.steady_ned.allFinite(), "WindField", "steady_ned norm [m/s]", options_.steady_ned.norm(),
          "must be finite");
  for (const DiscreteGust& g : options_.gusts) g.validate();
  if (options_.turbulence) dryden_.emplace(*options_.turbulence);
  const Eigen::Vector2d horizontal = options_.steady_ned.head<2>();
  // Below 0.1 m/s the mean-wind direction is noise; North is as good as any.
  axis_heading_ = horizontal.norm() > 0.1 ? std::atan2(horizontal(1), horizontal(0)) : 0.0;
}

void WindField::advance_turbulence(double dt, double altitude_agl, double airspeed) {
  if (dryden_) dryden_->step(dt, altitude_agl, airspeed);
}

WindSample WindField::sample(double t) const {
  WindSample s;
  s.velocity_ned = options_.steady_ned;
  for (const DiscreteGust& g : options_.gusts) s.velocity_ned += g.velocity_ned(t);
  if (dryden_) {
    s.velocity_ned += dryden_->velocity_ned(axis_heading_);
    s.angular_rate = dryden_->angular_rate();
  }
  return s;
}

}  // namespace vdt::dynamics
