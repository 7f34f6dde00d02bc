#include "vdt/propulsion/rate_limited_actuator.hpp"

#include <algorithm>

#include "validation.hpp"

namespace vdt::propulsion {

void RateLimitedActuatorParams::validate(const std::string& name) const {
  detail::requirePositive(name + ".time_constant_s", time_constant_s);
  detail::requirePositive(name + ".rate_limit_rad_s", rate_limit_rad_s);
  detail::requireFinite(name + ".min_position_rad", min_position_rad);
  detail::requireFinite(name + ".max_position_rad", max_position_rad);
  if (!(max_position_rad > min_position_rad)) {
    throw ParameterError(name + ".max_position_rad", max_position_rad,
                         "must exceed min_position_rad " + std::to_string(min_position_rad));
  }
}

RateLimitedActuator::RateLimitedActuator(const RateLimitedActuatorParams& params, const std::string& name)
    : params_(params) {
  params_.validate(name);
}

double RateLimitedActuator::clampCommand(double command) const {
  return std::clamp(command, params_.min_position_rad, params_.max_position_rad);
}

double RateLimitedActuator::derivative(double position, double command) const {
  const double rate = std::clamp((clampCommand(command) - position) / params_.time_constant_s,
                                 -params_.rate_limit_rad_s, params_.rate_limit_rad_s);
  // Mechanical stops: a state that sits on (or numerically past) a limit may only move back.
  if (position >= params_.max_position_rad && rate > 0.0) return 0.0;
  if (position <= params_.min_position_rad && rate < 0.0) return 0.0;
  return rate;
}

RateLimitedActuatorParams kp2TiltActuator() {
  return RateLimitedActuatorParams{};
}

}  // namespace vdt::propulsion
