#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace vdt::dynamics {

// Turbulence intensities and scale lengths of the MIL-F-8785C / MIL-HDBK-1797 low-altitude Dryden
// model (h between 10 and 1000 ft AGL; inputs outside are clamped to that band):
//   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2   (h in ft; converted to m)
//   sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
// W20 is the mean wind speed at 20 ft (light 15 kt = 7.7 m/s, moderate 30 kt, severe 45 kt).
struct DrydenScales {
  double sigma_u = 0.0, sigma_v = 0.0, sigma_w = 0.0;     // m/s
  double length_u = 0.0, length_v = 0.0, length_w = 0.0;  // m
};
DrydenScales dryden_low_altitude_scales(double altitude_agl, double wind_speed_20ft);

struct DrydenOptions {
  double wind_speed_20ft = 7.7;  // W20 [m/s]
  // Wingspan b [m] for the gust angular rates; 0 switches them off.
  double wingspan = 0.0;
  // The filters need a speed through the frozen turbulence field; hover (airspeed -> 0) would
  // freeze it, so the speed is floored here [m/s].
  double min_airspeed = 1.0;
  std::uint32_t seed = 1;
};

// Dryden turbulence as filtered white noise, advanced in discrete steps with exact discretisation:
// u_g is a first-order Gauss-Markov process (H = sigma sqrt(2L/(pi V)) / (1 + L/V s)); v_g and w_g
// use H = sigma sqrt(L/(pi V)) (1 + sqrt(3) L/V s) / (1 + L/V s)^2. The states are kept normalised
// to unit stationary covariance, so the output variance is sigma^2 at every step even when h and V
// change. Velocities are in turbulence axes: x along `axis_heading` (horizontal), y to its right,
// z down. The random engine (std::mt19937) is owned here: the same seed gives the same sequence.
class DrydenTurbulence {
 public:
  explicit DrydenTurbulence(DrydenOptions options);

  // Advances by dt [s] > 0 at the given height above ground [m] and airspeed [m/s].
  void step(double dt, double altitude_agl, double airspeed);
  void reset(std::uint32_t seed);

  // (u_g, v_g, w_g) in turbulence axes [m/s].
  Eigen::Vector3d velocity() const;
  Eigen::Vector3d velocity_ned(double axis_heading) const;
  // (p_g, q_g, r_g) [rad/s], MIL-F-8785C upper signs: q_g = (s/V)/(1 + 4b/(pi V) s) w_g,
  // r_g = -(s/V)/(1 + 3b/(pi V) s) v_g; zero when wingspan is 0.
  Eigen::Vector3d angular_rate() const;
  // Intensities and lengths used in the last step.
  const DrydenScales& scales() const { return scales_; }
  const DrydenOptions& options() const { return options_; }

 private:
  DrydenOptions options_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  DrydenScales scales_{};
  double xu_ = 0.0;
  Eigen::Vector2d xv_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d xw_ = Eigen::Vector2d::Zero();
  double xp_ = 0.0;
  double sigma_p_ = 0.0;
  double lowpass_q_ = 0.0, lowpass_r_ = 0.0;  // w_g and v_g low-passed for the rate filters
  double rate_q_ = 0.0, rate_r_ = 0.0;
  bool lowpass_primed_ = false;
};

}  // namespace vdt::dynamics
