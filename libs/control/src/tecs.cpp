#include "vdt/control/tecs.hpp"

#include <algorithm>

#include "vdt/control/errors.hpp"

namespace vdt::control {

namespace {
constexpr double kG = 9.80665;
}

void TecsParams::validate() const {
  require_in("fixed_wing.tecs.airspeed_min_mps", airspeed_min_mps, 1.0, 100.0);
  require_in("fixed_wing.tecs.airspeed_max_mps", airspeed_max_mps, airspeed_min_mps, 100.0);
  require_in("fixed_wing.tecs.airspeed_trim_mps", airspeed_trim_mps, airspeed_min_mps, airspeed_max_mps);
  require_in("fixed_wing.tecs.altitude_gain", altitude_gain, 0.0, 5.0);
  require_in("fixed_wing.tecs.airspeed_gain", airspeed_gain, 0.0, 5.0);
  require_in("fixed_wing.tecs.climb_max_mps", climb_max_mps, 0.0, 20.0);
  require_in("fixed_wing.tecs.sink_max_mps", sink_max_mps, 0.0, 20.0);
  require_in("fixed_wing.tecs.acceleration_max_mps2", acceleration_max_mps2, 0.0, 20.0);
  require_in("fixed_wing.tecs.thrust_max_n", thrust_max_n, 0.0, 1000.0);
  require_in("fixed_wing.tecs.thrust_trim_n", thrust_trim_n, 0.0, thrust_max_n);
  require_in("fixed_wing.tecs.thrust_damping", thrust_damping, 0.0, 20.0);
  require_in("fixed_wing.tecs.thrust_integral", thrust_integral, 0.0, 20.0);
  require_in("fixed_wing.tecs.pitch_min_deg", pitch_min_rad, -1.0, 0.0);
  require_in("fixed_wing.tecs.pitch_max_deg", pitch_max_rad, 0.0, 1.0);
  require_in("fixed_wing.tecs.pitch_trim_deg", pitch_trim_rad, pitch_min_rad, pitch_max_rad);
  require_in("fixed_wing.tecs.speed_weight", speed_weight, 0.0, 2.0);
  require_in("fixed_wing.tecs.pitch_damping", pitch_damping, 0.0, 20.0);
  require_in("fixed_wing.tecs.pitch_integral", pitch_integral, 0.0, 20.0);
  require_in("fixed_wing.tecs.mass_kg", mass_kg, 0.1, 1000.0);
}

Tecs::Tecs(const TecsParams& p) : p_(p) { p_.validate(); }

void Tecs::reset() {
  thrust_i_ = 0.0;
  pitch_i_ = 0.0;
}

TecsOutput Tecs::update(double h_sp, double v_sp_in, double h, double h_dot, double v_in, double v_dot,
                        double dt, double speed_weight, double climb_rate_ff) {
  const double v_sp = std::clamp(v_sp_in, p_.airspeed_min_mps, p_.airspeed_max_mps);
  const double v = std::max(v_in, p_.airspeed_min_mps);  // the energy rates divide by it
  const double h_dot_sp =
      std::clamp(climb_rate_ff + p_.altitude_gain * (h_sp - h), -p_.sink_max_mps, p_.climb_max_mps);
  const double v_dot_sp =
      std::clamp(p_.airspeed_gain * (v_sp - v_in), -p_.acceleration_max_mps2, p_.acceleration_max_mps2);
  // Specific energy rates expressed as climb rates [m/s].
  const double ste_sp = h_dot_sp + v * v_dot_sp / kG;
  const double ste = h_dot + v * v_dot / kG;
  // Balance rates weighted as PX4: SEB = SPE (2 - w) - SKE w (scaled back by 1/2 at w = 1).
  const double w = speed_weight >= 0.0 ? std::min(speed_weight, 2.0) : p_.speed_weight;
  const double seb_sp = 0.5 * (h_dot_sp * (2.0 - w) - v * v_dot_sp / kG * w);
  const double seb = 0.5 * (h_dot * (2.0 - w) - v * v_dot / kG * w);

  const double to_thrust = p_.mass_kg * kG / v;  // power per climb rate / speed
  const double thrust_unlimited = p_.thrust_trim_n + to_thrust * (ste_sp + p_.thrust_damping * (ste_sp - ste)) + thrust_i_;
  TecsOutput out;
  out.thrust_n = std::clamp(thrust_unlimited, 0.0, p_.thrust_max_n);
  const bool thrust_sat = thrust_unlimited != out.thrust_n;
  if (!thrust_sat || (thrust_unlimited > p_.thrust_max_n) != (ste_sp - ste > 0.0)) {
    thrust_i_ += p_.thrust_integral * to_thrust * (ste_sp - ste) * dt;
    thrust_i_ = std::clamp(thrust_i_, -p_.thrust_max_n, p_.thrust_max_n);
  }
  const double pitch_unlimited = p_.pitch_trim_rad + (seb_sp + p_.pitch_damping * (seb_sp - seb)) / v + pitch_i_;
  out.pitch_rad = std::clamp(pitch_unlimited, p_.pitch_min_rad, p_.pitch_max_rad);
  if (pitch_unlimited == out.pitch_rad || (pitch_unlimited > p_.pitch_max_rad) != (seb_sp - seb > 0.0)) {
    pitch_i_ = std::clamp(pitch_i_ + p_.pitch_integral * (seb_sp - seb) / v * dt, -0.3, 0.3);
  }
  return out;
}

}  // namespace vdt::control
