#include "vdt/dynamics/atmosphere.hpp"

#include <cmath>
#include <iterator>

#include "vdt/dynamics/errors.hpp"

namespace vdt::dynamics {
namespace {

struct Layer {
  double base;   // geopotential altitude [m]
  double lapse;  // K/m
};
// Base temperatures and pressures follow from T0, p0 and the lapse rates, so only these are listed.
constexpr Layer kLayers[] = {{0.0, -0.0065}, {11000.0, 0.0}, {20000.0, 0.001}};

}  // namespace

Atmosphere::Atmosphere(AtmosphereOptions options) : options_(options) {
  require(std::isfinite(options_.origin_altitude), "Atmosphere", "origin_altitude [m]",
          options_.origin_altitude, "must be finite");
  require(std::isfinite(options_.temperature_offset) && std::abs(options_.temperature_offset) < 100.0,
          "Atmosphere", "temperature_offset [K]", options_.temperature_offset,
          "must be finite and within +/-100 K");
}

AtmosphereState Atmosphere::at_altitude(double altitude_msl) const {
  require(std::isfinite(altitude_msl) && altitude_msl >= kMinAltitude && altitude_msl <= kMaxAltitude,
          "Atmosphere::at_altitude", "geometric altitude [m]", altitude_msl,
          "outside the model range -5 km .. 32 km");
  using C = IsaConstants;
  const double h = C::kEarthRadius * altitude_msl / (C::kEarthRadius + altitude_msl);

  double t_base = C::kT0;
  double p_base = C::kP0;
  double temperature = C::kT0;
  double pressure = C::kP0;
  const int n = static_cast<int>(std::size(kLayers));
  for (int i = 0; i < n; ++i) {
    const Layer& layer = kLayers[i];
    const double top = i + 1 < n ? kLayers[i + 1].base : kMaxAltitude;
    // The first layer also carries altitudes below sea level (dh < 0).
    const double dh = (i + 1 < n && h > top ? top : h) - layer.base;
    temperature = t_base + layer.lapse * dh;
    if (layer.lapse == 0.0) {
      pressure = p_base * std::exp(-C::kG0 * dh / (C::kR * t_base));
    } else {
      pressure = p_base * std::pow(temperature / t_base, -C::kG0 / (C::kR * layer.lapse));
    }
    if (i + 1 >= n || h <= top) break;
    t_base = temperature;
    p_base = pressure;
  }

  AtmosphereState s;
  s.temperature = temperature + options_.temperature_offset;
  s.pressure = pressure;
  s.density = pressure / (C::kR * s.temperature);
  s.speed_of_sound = std::sqrt(C::kGamma * C::kR * s.temperature);
  return s;
}

}  // namespace vdt::dynamics
