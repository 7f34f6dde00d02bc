#pragma once
// Aileron and ruddervator servos as ODE states for the vehicle integrator, with the mixing from
// equivalent commands and back (conventions in ruddervator_mixer.hpp).

#include <array>
#include <span>

#include "vdt/propulsion/rate_limited_actuator.hpp"
#include "vdt/propulsion/ruddervator_mixer.hpp"

namespace vdt::propulsion {

// Hobby-class digital servo figures (estimates): 0.1 s per 60 deg unloaded, about half that rate
// under air load; +/-25 deg travel.
RateLimitedActuatorParams kp2SurfaceServo();

struct ControlSurfaceParams {
  RateLimitedActuatorParams aileron_servo = kp2SurfaceServo();
  RateLimitedActuatorParams ruddervator_servo = kp2SurfaceServo();
  double ruddervator_rudder_sign = 1.0;  // upright V assumed (KP-2 drawings not available)

  void validate() const;  // throws ParameterError
};

struct SurfaceCommand {
  double aileron_rad = 0.0;
  double elevator_rad = 0.0;
  double rudder_rad = 0.0;
};

struct SurfaceOutputs {
  // Equivalent deflections of the surfaces' actual positions: what the AeroDB consumes.
  SurfaceCommand equivalent{};
  // Equivalent of the commands after mixing and saturation.
  SurfaceCommand achievable_command{};
  bool aileron_saturated = false;
  bool elevator_saturated = false;
  bool rudder_saturated = false;
};

class ControlSurfaceSystem {
 public:
  static constexpr int kStates = 4;
  static constexpr int kAileronLeft = 0;
  static constexpr int kAileronRight = 1;
  static constexpr int kRuddervatorLeft = 2;
  static constexpr int kRuddervatorRight = 3;

  explicit ControlSurfaceSystem(const ControlSurfaceParams& params = ControlSurfaceParams{});

  void derivatives(std::span<const double, kStates> x, const SurfaceCommand& command,
                   std::span<double, kStates> xdot, SurfaceOutputs& out) const;
  SurfaceCommand equivalent(std::span<const double, kStates> x) const;

  const RuddervatorMixer& ruddervatorMixer() const { return ruddervator_mixer_; }
  const AileronMixer& aileronMixer() const { return aileron_mixer_; }
  const ControlSurfaceParams& params() const { return params_; }

 private:
  ControlSurfaceParams params_;
  RateLimitedActuator aileron_;
  RateLimitedActuator ruddervator_;
  RuddervatorMixer ruddervator_mixer_;
  AileronMixer aileron_mixer_;
};

}  // namespace vdt::propulsion
