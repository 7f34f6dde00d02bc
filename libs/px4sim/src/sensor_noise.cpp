#include "vdt/px4sim/sensor_noise.hpp"

#include <cmath>

#include "vdt/px4sim/errors.hpp"

namespace vdt::px4sim {

void SensorNoiseParams::validate() const {
  const std::pair<const char*, double> sigmas[] = {
      {"noise.position_m", position_m},         {"noise.velocity_mps", velocity_mps},
      {"noise.attitude", attitude_rad},         {"noise.body_rate", body_rate_rad_s},
      {"noise.airspeed_mps", airspeed_mps},     {"noise.battery_voltage_v", battery_voltage_v}};
  for (const auto& [key, v] : sigmas) {
    if (!std::isfinite(v) || v < 0.0) throw Px4ParameterError(key, v, "a standard deviation must be >= 0");
  }
}

SensorNoise::SensorNoise(const SensorNoiseParams& p) : p_(p), rng_(p.seed) { p_.validate(); }

double SensorNoise::draw(double sigma) { return sigma > 0.0 ? sigma * normal_(rng_) : 0.0; }

VehicleSnapshot SensorNoise::apply(VehicleSnapshot s) {
  for (int i = 0; i < 3; ++i) s.position_ned[i] += draw(p_.position_m);
  for (int i = 0; i < 3; ++i) s.velocity_ned[i] += draw(p_.velocity_mps);
  for (int i = 0; i < 3; ++i) s.body_rate[i] += draw(p_.body_rate_rad_s);
  const Eigen::Vector3d tilt(draw(p_.attitude_rad), draw(p_.attitude_rad), draw(p_.attitude_rad));
  if (tilt.norm() > 0.0) {
    s.attitude = (s.attitude * Eigen::Quaterniond(Eigen::AngleAxisd(tilt.norm(), tilt.normalized()))).normalized();
  }
  s.airspeed_mps = std::max(0.0, s.airspeed_mps + draw(p_.airspeed_mps));
  s.battery_voltage_v += draw(p_.battery_voltage_v);
  return s;
}

}  // namespace vdt::px4sim
