#pragma once
// BLDC motor + ESC of one propulsion unit: first-order speed lag towards a throttle- and
// voltage-dependent command, and the electrical power drawn for a given shaft load.

namespace vdt::propulsion {

struct MotorParams {
  // First-order lag of rotor speed. 0.05 s: J / (Kt^2/R + 2Q/omega) with J = 4.2e-4 kg m^2,
  // Kt = 0.0151 N m/A, R = 0.031 ohm and hover torque gives 0.046 s (docs/PROPULSION.md).
  double time_constant_s = 0.05;
  // Supply voltage at which full throttle reaches the propeller's reference speed. With it the
  // effective speed constant is reference_speed / reference_voltage (631 rpm/V for the KP-2;
  // the datasheet 435 rpm/V cannot reach 10,600 rpm on 4S, see docs/PROPULSION.md).
  double reference_voltage_v = 16.8;
  double winding_resistance_ohm = 0.031;  // kp2.md
  double no_load_current_a = 1.4;         // kp2.md
  double peak_current_a = 72.0;           // kp2.md; reported by the model, not enforced
  double esc_efficiency = 0.95;           // estimate for a hobby-grade ESC at mid/high throttle

  void validate() const;  // throws ParameterError
};

struct MotorElectrical {
  double motor_current_a = 0.0;  // DC-equivalent winding current Q/Kt + I0
  double input_power_w = 0.0;    // drawn from the bus, ESC loss included
};

class Motor {
 public:
  // reference_omega_rad_s: the propeller's full-throttle static speed at the reference voltage.
  Motor(const MotorParams& params, double reference_omega_rad_s);

  // "rpm ~ throttle * voltage": throttle in [0, 1] (clamped), supply_v the loaded bus voltage.
  double speedCommand(double throttle, double supply_v) const;
  double speedDerivative(double omega_rad_s, double command_rad_s) const {
    return (command_rad_s - omega_rad_s) / params_.time_constant_s;
  }
  MotorElectrical electrical(double omega_rad_s, double shaft_torque_nm) const;

  double speedConstant() const { return kv_; }  // rad/s per volt (effective)
  double torqueConstant() const { return 1.0 / kv_; }
  const MotorParams& params() const { return params_; }

 private:
  MotorParams params_;
  double kv_;
};

}  // namespace vdt::propulsion
