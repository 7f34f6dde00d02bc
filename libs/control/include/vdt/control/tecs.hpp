#pragma once
// Total-energy control (PX4 TECS, simplified): the total specific energy rate is controlled with thrust,
// the balance between potential and kinetic energy with pitch.
#include <Eigen/Core>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct TecsParams {
  double airspeed_trim_mps = 25.0, airspeed_min_mps = 15.0, airspeed_max_mps = 30.0;
  double altitude_gain = 0.2;        // 1 / FW_T_ALT_TC [1/s]: altitude error -> climb rate
  double airspeed_gain = 0.2;        // 1 / FW_T_TAS_TC [1/s]: airspeed error -> acceleration
  double climb_max_mps = 3.0, sink_max_mps = 3.0;
  double acceleration_max_mps2 = 2.0;
  double thrust_trim_n = 10.6;       // both front rotors at the 25 m/s airplane-mode trim
  double thrust_max_n = 90.0;
  double thrust_damping = 1.0;       // on the total energy rate error (x m g / V)
  double thrust_integral = 0.3;      // [1/s]
  double speed_weight = 0.5;         // FW_T_SPDWEIGHT: 0 pitch holds altitude only .. 2 airspeed only
  double pitch_trim_rad = 0.0;
  double pitch_damping = 0.5;
  double pitch_integral = 0.1;       // [1/s]
  double pitch_min_rad = -0.2617993877991494, pitch_max_rad = 0.2617993877991494;
  double mass_kg = 11.828;
  static const ParamSet<TecsParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

struct TecsOutput {
  double thrust_n = 0.0;
  double pitch_rad = 0.0;
};

class Tecs {
 public:
  explicit Tecs(const TecsParams& p);
  // altitude (up, m), climb rate (up, m/s), airspeed and its rate. speed_weight >= 0 overrides the parameter
  // (transitions fly with 0: pitch holds the altitude while the thrust brings the speed up). climb_rate_ff is
  // the altitude setpoint's own rate (a ramping setpoint is then followed without the P lag).
  TecsOutput update(double altitude_sp, double airspeed_sp, double altitude, double climb_rate,
                    double airspeed, double airspeed_rate, double dt, double speed_weight = -1.0,
                    double climb_rate_ff = 0.0);
  void reset();
  const TecsParams& params() const { return p_; }

 private:
  TecsParams p_;
  double thrust_i_ = 0.0;
  double pitch_i_ = 0.0;
};

}  // namespace vdt::control
