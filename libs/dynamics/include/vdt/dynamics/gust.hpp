#pragma once

#include <Eigen/Core>

namespace vdt::dynamics {

// Discrete "1 - cosine" gust in time: it rises as A/2 (1 - cos(pi tau / ramp_time)) over
// ramp_time, holds A for hold_time, then falls with the mirrored shape. hold_time = 0 gives the
// full 1-cosine pulse of length 2 ramp_time; hold_time = infinity gives the MIL-F-8785C
// ramp-and-hold gust. A gust given in distance d_m converts with ramp_time = d_m / airspeed.
struct DiscreteGust {
  double start_time = 0.0;                                  // s
  double ramp_time = 1.0;                                   // s, > 0
  double hold_time = 0.0;                                   // s, >= 0 (may be infinite)
  Eigen::Vector3d amplitude_ned = Eigen::Vector3d::Zero();  // m/s

  // Throws InvalidParameter naming the field.
  void validate() const;
  // Gust wind velocity in NED at time t.
  Eigen::Vector3d velocity_ned(double t) const;
};

}  // namespace vdt::dynamics
