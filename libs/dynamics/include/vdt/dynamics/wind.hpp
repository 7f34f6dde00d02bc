#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vdt/dynamics/dryden.hpp"
#include "vdt/dynamics/gust.hpp"

namespace vdt::dynamics {

struct WindOptions {
  Eigen::Vector3d steady_ned = Eigen::Vector3d::Zero();  // m/s, the velocity of the air (blowing toward)
  std::vector<DiscreteGust> gusts;
  std::optional<DrydenOptions> turbulence;
};

struct WindSample {
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  // air velocity in NED [m/s]
  Eigen::Vector3d angular_rate = Eigen::Vector3d::Zero();  // Dryden p_g, q_g, r_g [rad/s] (if enabled)
};

// Steady wind + discrete gusts + Dryden turbulence. Turbulence axes are aligned with the steady
// horizontal wind (MIL-HDBK-1797 low-altitude convention), or with North in calm air. The caller
// advances the turbulence once per frame and samples the field for the frame.
class WindField {
 public:
  explicit WindField(WindOptions options);

  void advance_turbulence(double dt, double altitude_agl, double airspeed);
  WindSample sample(double t) const;

  const WindOptions& options() const { return options_; }
  double turbulence_axis_heading() const { return axis_heading_; }

 private:
  WindOptions options_;
  std::optional<DrydenTurbulence> dryden_;
  double axis_heading_ = 0.0;
};

}  // namespace vdt::dynamics
