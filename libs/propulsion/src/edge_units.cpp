#include "vdt/propulsion/edge_units.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vdt/propulsion/errors.hpp"

namespace vdt::propulsion {

double throttleFromPwm(double pulse_us) {
  if (!std::isfinite(pulse_us)) throw InputError("pwm_pulse_us", pulse_us, "must be finite");
  return std::clamp((pulse_us - kPwmMinUs) / (kPwmMaxUs - kPwmMinUs), 0.0, 1.0);
}

double pwmFromThrottle(double throttle) {
  return kPwmMinUs + std::clamp(throttle, 0.0, 1.0) * (kPwmMaxUs - kPwmMinUs);
}

double tiltFromDegrees(double deg) {
  return deg * std::numbers::pi / 180.0;
}
double tiltToDegrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

double tiltFromPx4(double px4_tilt) {
  return (1.0 - px4_tilt) * 0.5 * std::numbers::pi;
}
double tiltToPx4(double delta_t_rad) {
  return 1.0 - delta_t_rad / (0.5 * std::numbers::pi);
}

}  // namespace vdt::propulsion
