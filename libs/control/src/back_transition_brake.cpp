#include "vdt/control/back_transition_brake.hpp"

#include <algorithm>
#include <cmath>

namespace vdt::control {

BackTransitionBrake::BackTransitionBrake(const VtolParams& p) : p_(p) {
  p_.validate();
}

double BackTransitionBrake::update(const Eigen::Vector2d& v, const Eigen::Vector2d& a, double dt) {
  if (!a.allFinite() || v.norm() < 1e-3) return pitch_;
  const double along = a.dot(v.normalized());  // negative while braking
  // Positive: braking too gently, pitch up more.
  const double error = deceleration_setpoint_mps2() + along;
  const bool stop = (pitch_ >= p_.b_pitch_max_rad && error > 0.0) || (pitch_ <= 0.0 && error < 0.0);
  if (!stop) pitch_ += p_.b_dec_i * error * dt;
  pitch_ = std::clamp(pitch_, 0.0, p_.b_pitch_max_rad);
  return pitch_;
}

}  // namespace vdt::control
