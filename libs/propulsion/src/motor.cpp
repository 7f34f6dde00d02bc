#include "vdt/propulsion/motor.hpp"

#include <algorithm>

#include "validation.hpp"

namespace vdt::propulsion {

void MotorParams::validate() const {
  detail::requirePositive("motor.time_constant_s", time_constant_s);
  detail::requirePositive("motor.reference_voltage_v", reference_voltage_v);
  detail::requireNonNegative("motor.winding_resistance_ohm", winding_resistance_ohm);
  detail::requireNonNegative("motor.no_load_current_a", no_load_current_a);
  detail::requirePositive("motor.peak_current_a", peak_current_a);
  detail::requireFinite("motor.esc_efficiency", esc_efficiency);
  if (!(esc_efficiency > 0.0 && esc_efficiency <= 1.0)) {
    throw ParameterError("motor.esc_efficiency", esc_efficiency, "must lie in (0, 1]");
  }
}

Motor::Motor(const MotorParams& params, double reference_omega_rad_s) : params_(params), kv_(0.0) {
  params_.validate();
  detail::requirePositive("motor.reference_omega_rad_s", reference_omega_rad_s);
  kv_ = reference_omega_rad_s / params_.reference_voltage_v;
}

double Motor::speedCommand(double throttle, double supply_v) const {
  return std::clamp(throttle, 0.0, 1.0) * kv_ * std::max(supply_v, 0.0);
}

MotorElectrical Motor::electrical(double omega, double torque) const {
  MotorElectrical e;
  const double w = std::max(omega, 0.0);
  const double q = std::max(torque, 0.0);
  e.motor_current_a = q * kv_ + params_.no_load_current_a;
  // V_m I = (w/Kv + I R) I = Q w + I0 w / Kv + I^2 R.
  const double motor_power = q * w + params_.no_load_current_a * w / kv_ +
                             e.motor_current_a * e.motor_current_a * params_.winding_resistance_ohm;
  e.input_power_w = motor_power / params_.esc_efficiency;
  return e;
}

}  // namespace vdt::propulsion
