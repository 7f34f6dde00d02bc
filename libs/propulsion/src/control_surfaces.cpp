#include "vdt/propulsion/control_surfaces.hpp"

#include <cmath>
#include <numbers>

#include "validation.hpp"

namespace vdt::propulsion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const ControlSurfaceParams& checked(const ControlSurfaceParams& p) {
  p.validate();
  return p;
}

SurfaceRange rangeOf(const RateLimitedActuatorParams& p) {
  return {p.min_position_rad, p.max_position_rad};
}

void requireFiniteCommand(const char* name, double v) {
  if (!std::isfinite(v)) throw InputError(name, v, "must be finite");
}

}  // namespace

RateLimitedActuatorParams kp2SurfaceServo() {
  RateLimitedActuatorParams p;
  p.time_constant_s = 0.03;
  p.rate_limit_rad_s = 300.0 * kDeg;
  p.min_position_rad = -25.0 * kDeg;
  p.max_position_rad = 25.0 * kDeg;
  return p;
}

void ControlSurfaceParams::validate() const {
  aileron_servo.validate("control_surfaces.aileron_servo");
  ruddervator_servo.validate("control_surfaces.ruddervator_servo");
  if (ruddervator_rudder_sign != 1.0 && ruddervator_rudder_sign != -1.0) {
    throw ParameterError("control_surfaces.ruddervator_rudder_sign", ruddervator_rudder_sign,
                         "must be +1 or -1");
  }
}

ControlSurfaceSystem::ControlSurfaceSystem(const ControlSurfaceParams& params)
    : params_(checked(params)),
      aileron_(params_.aileron_servo, "control_surfaces.aileron_servo"),
      ruddervator_(params_.ruddervator_servo, "control_surfaces.ruddervator_servo"),
      ruddervator_mixer_(rangeOf(params_.ruddervator_servo), params_.ruddervator_rudder_sign),
      aileron_mixer_(rangeOf(params_.aileron_servo)) {}

SurfaceCommand ControlSurfaceSystem::equivalent(std::span<const double, kStates> x) const {
  const ElevatorRudder er = ruddervator_mixer_.unmix({x[kRuddervatorLeft], x[kRuddervatorRight]});
  return {aileron_mixer_.unmix({x[kAileronLeft], x[kAileronRight]}), er.elevator_rad, er.rudder_rad};
}

void ControlSurfaceSystem::derivatives(std::span<const double, kStates> x, const SurfaceCommand& command,
                                       std::span<double, kStates> xdot, SurfaceOutputs& out) const {
  requireFiniteCommand("aileron_rad", command.aileron_rad);
  requireFiniteCommand("elevator_rad", command.elevator_rad);
  requireFiniteCommand("rudder_rad", command.rudder_rad);
  const AileronMix a = aileron_mixer_.mix(command.aileron_rad);
  const MixResult rv = ruddervator_mixer_.mix({command.elevator_rad, command.rudder_rad});
  xdot[kAileronLeft] = aileron_.derivative(x[kAileronLeft], a.surfaces.left_rad);
  xdot[kAileronRight] = aileron_.derivative(x[kAileronRight], a.surfaces.right_rad);
  xdot[kRuddervatorLeft] = ruddervator_.derivative(x[kRuddervatorLeft], rv.surfaces.left_rad);
  xdot[kRuddervatorRight] = ruddervator_.derivative(x[kRuddervatorRight], rv.surfaces.right_rad);
  out.equivalent = equivalent(x);
  out.achievable_command = {a.achieved_rad, rv.achieved.elevator_rad, rv.achieved.rudder_rad};
  out.aileron_saturated = a.saturated;
  out.elevator_saturated = rv.elevator_saturated;
  out.rudder_saturated = rv.rudder_saturated;
}

}  // namespace vdt::propulsion
