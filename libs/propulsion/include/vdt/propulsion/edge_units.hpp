#pragma once
// Conversions used only at the edges (RC/PX4 outputs, configs, UI) into the library's internal
// units: normalised throttle [0, 1] and the paper's tilt angle delta_t in radians.

namespace vdt::propulsion {

constexpr double kPwmMinUs = 1000.0;
constexpr double kPwmMaxUs = 2000.0;

// 1000 us -> 0, 2000 us -> 1, clamped. Throws InputError for a non-finite pulse width.
double throttleFromPwm(double pulse_us);
double pwmFromThrottle(double throttle);  // clamped to [1000, 2000]

double tiltFromDegrees(double delta_t_deg);  // delta_t: 90 deg VTOL .. 0 cruise
double tiltToDegrees(double delta_t_rad);

// PX4 tilt-rotor convention: 0 = multicopter (rotors up), 1 = fixed wing (rotors forward).
double tiltFromPx4(double px4_tilt);
double tiltToPx4(double delta_t_rad);

}  // namespace vdt::propulsion
