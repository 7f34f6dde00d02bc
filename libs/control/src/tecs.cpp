#include "vdt/control/tecs.hpp"

#include <algorithm>

#include "vdt/control/param_table.hpp"

namespace vdt::control {

namespace {
constexpr double kG = 9.80665;
}

const ParamSet<TecsParams>& TecsParams::table() {
  using P = TecsParams;
  using units::si;
  static const ParamSet<P> set{
      "fixed_wing.tecs",
      "Total-energy control: the energy rate with thrust, the balance of height and speed with pitch.",
      {
          {"airspeed_trim_mps", &P::airspeed_trim_mps, si("m/s"), 1.0, 100.0, "FW_AIRSPD_TRIM"},
          {"airspeed_min_mps", &P::airspeed_min_mps, si("m/s"), 1.0, 100.0, "FW_AIRSPD_MIN"},
          {"airspeed_max_mps", &P::airspeed_max_mps, si("m/s"), 1.0, 100.0, "FW_AIRSPD_MAX"},
          {"altitude_gain", &P::altitude_gain, si("1/s"), 0.0, 5.0,
           "1 / FW_T_ALT_TC: altitude error to climb rate"},
          {"airspeed_gain", &P::airspeed_gain, si("1/s"), 0.0, 5.0,
           "1 / FW_T_TAS_TC: airspeed error to acceleration"},
          {"climb_max_mps", &P::climb_max_mps, si("m/s"), 0.0, 20.0, "FW_T_CLMB_MAX"},
          {"sink_max_mps", &P::sink_max_mps, si("m/s"), 0.0, 20.0, "FW_T_SINK_MAX"},
          {"acceleration_max_mps2", &P::acceleration_max_mps2, si("m/s^2"), 0.0, 20.0, "airspeed rate limit"},
          {"thrust_trim_n", &P::thrust_trim_n, si("N"), 0.0, 1000.0,
           "front-rotor thrust at the airplane-mode trim"},
          {"thrust_max_n", &P::thrust_max_n, si("N"), 0.0, 1000.0, "largest forward thrust"},
          {"thrust_damping", &P::thrust_damping, si("-"), 0.0, 20.0,
           "on the total energy rate error (x m g / V)"},
          {"thrust_integral", &P::thrust_integral, si("1/s"), 0.0, 20.0, "integral of the energy rate error"},
          {"pitch_trim_deg", &P::pitch_trim_rad, units::kDeg, -30.0, 30.0,
           "pitch at zero energy balance error"},
          {"speed_weight", &P::speed_weight, si("-"), 0.0, 2.0,
           "FW_T_SPDWEIGHT: 0 pitch holds altitude only .. 2 airspeed only"},
          {"pitch_damping", &P::pitch_damping, si("-"), 0.0, 20.0, "on the energy balance rate error"},
          {"pitch_integral", &P::pitch_integral, si("1/s"), 0.0, 20.0,
           "integral of the energy balance error"},
          {"pitch_min_deg", &P::pitch_min_rad, units::kDeg, -60.0, 0.0, "FW_P_LIM_MIN"},
          {"pitch_max_deg", &P::pitch_max_rad, units::kDeg, 0.0, 60.0, "FW_P_LIM_MAX"},
          {"mass_kg", &P::mass_kg, si("kg"), 0.1, 1000.0, "vehicle mass (energy to force)"},
      },
      {},
      {{"airspeed_max_mps", Relation::kAtLeast, "airspeed_min_mps"},
       {"airspeed_trim_mps", Relation::kAtLeast, "airspeed_min_mps"},
       {"airspeed_trim_mps", Relation::kAtMost, "airspeed_max_mps"},
       {"thrust_trim_n", Relation::kAtMost, "thrust_max_n"},
       {"pitch_trim_deg", Relation::kAtLeast, "pitch_min_deg"},
       {"pitch_trim_deg", Relation::kAtMost, "pitch_max_deg"}}};
  return set;
}

void TecsParams::validate() const {
  check_params(table(), *this, std::string(table().path));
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
