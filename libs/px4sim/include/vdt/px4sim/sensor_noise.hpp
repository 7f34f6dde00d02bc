#pragma once
// White Gaussian noise on the telemetry of the "real" aircraft, reproducible from a seed.
#include <cstdint>
#include <random>

#include "vdt/px4sim/telemetry.hpp"

namespace vdt::px4sim {

struct SensorNoiseParams {
  double position_m = 0.0;        // 1 sigma per axis
  double velocity_mps = 0.0;
  double attitude_rad = 0.0;      // small rotation about each body axis
  double body_rate_rad_s = 0.0;
  double airspeed_mps = 0.0;
  double battery_voltage_v = 0.0;
  std::uint32_t seed = 1;
  void validate() const;  // throws Px4ParameterError on negative or non-finite sigmas
};

class SensorNoise {
 public:
  explicit SensorNoise(const SensorNoiseParams& p);
  VehicleSnapshot apply(VehicleSnapshot s);
  const SensorNoiseParams& params() const { return p_; }

 private:
  double draw(double sigma);
  SensorNoiseParams p_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace vdt::px4sim
