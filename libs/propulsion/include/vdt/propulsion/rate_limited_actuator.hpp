#pragma once
// Position servo: first-order lag towards the (position-limited) command, with a rate limit.
// Used for the rotor tilt and for the control-surface servos.

#include <string>

namespace vdt::propulsion {

struct RateLimitedActuatorParams {
  double time_constant_s = 0.1;
  double rate_limit_rad_s = 0.2617993877991494;  // 15 deg/s (kp2.md tilt rate)
  double min_position_rad = 0.0;
  double max_position_rad = 1.5707963267948966;  // pi/2

  void validate(const std::string& name) const;  // throws ParameterError naming name.<field>
};

class RateLimitedActuator {
 public:
  static constexpr int kStates = 1;

  RateLimitedActuator(const RateLimitedActuatorParams& params, const std::string& name);

  // d(position)/dt; never drives the position beyond its limits.
  double derivative(double position_rad, double command_rad) const;
  double clampCommand(double command_rad) const;
  const RateLimitedActuatorParams& params() const { return params_; }

 private:
  RateLimitedActuatorParams params_;
};

// Tilt of a front rotor pair member, delta_t (seed paper): pi/2 thrust up (VTOL) .. 0 thrust forward.
RateLimitedActuatorParams kp2TiltActuator();

}  // namespace vdt::propulsion
