#pragma once
// Back-transition braking (PX4 VtolType::update_and_get_backtransition_pitch_sp): the pitch-up setpoint is
// the integral of the deceleration error along the track, aiming 20 % above VT_B_DEC_MSS so that tracking
// errors do not carry the vehicle past its stop point, held in [0, pitch limit].
#include <Eigen/Core>

#include "vdt/control/vtol_transition.hpp"

namespace vdt::control {

class BackTransitionBrake {
 public:
  explicit BackTransitionBrake(const VtolParams& p);
  void reset() { pitch_ = 0.0; }
  // Pitch setpoint [rad] from the horizontal ground velocity and acceleration (NED).
  double update(const Eigen::Vector2d& velocity_ne, const Eigen::Vector2d& acceleration_ne, double dt);
  double pitch_rad() const { return pitch_; }
  double deceleration_setpoint_mps2() const { return 1.2 * p_.b_dec_mss; }

 private:
  VtolParams p_;
  double pitch_ = 0.0;
};

}  // namespace vdt::control
