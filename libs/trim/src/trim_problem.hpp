#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "vdt/trim/trim.hpp"
#include "vdt/vehicle/kp2_model.hpp"

// The trim NLP without Ipopt: unknowns, bounds, the state they imply and the constraint residuals. Kept apart
// from the Ipopt adapter so the formulation reads on its own.
namespace vdt::trim::detail {

namespace var {
inline constexpr int kPitch = 0;
inline constexpr int kRoll = 1;
inline constexpr int kThrottle = 2;  // 4
inline constexpr int kTilt = 6;      // 2 (left, right)
inline constexpr int kElevator = 8;
inline constexpr int kAileron = 9;
inline constexpr int kRudder = 10;
inline constexpr int kOmega = 11;  // 4, rotor speed / reference speed
inline constexpr int kRcVoltage = 15;
inline constexpr int kCount = 16;
}  // namespace var

// The full constraint set; a request uses a subset (active_constraints()).
namespace con {
inline constexpr int kAcceleration = 0;  // 6: u_dot, v_dot, w_dot, p_dot, q_dot, r_dot
inline constexpr int kMotor = 6;         // 4: omega_dot tau / omega_ref
inline constexpr int kRc = 10;           // 1: V_rc_dot tau_rc
inline constexpr int kMaxCount = 11;
}  // namespace con

using Decision = Eigen::Matrix<double, var::kCount, 1>;
using FullState = Eigen::Matrix<double, vehicle::layout::kSize, 1>;

class TrimProblem {
 public:
  TrimProblem(const vehicle::Kp2Model& model, const TrimRequest& request);

  // Symmetric requests trim the longitudinal problem: the left members (FL throttle and speed, RR from RL,
  // right tilt) mirror the right ones and roll, aileron and rudder are zero, so v_dot, p_dot and r_dot vanish
  // by symmetry and their rows (and the mirrored motor rows) would only make the Jacobian rank-deficient. The
  // reported residual still checks all six accelerations of the full model.
  int constraint_count() const { return static_cast<int>(active_.size()); }
  int active_constraint(int row) const { return active_[static_cast<std::size_t>(row)]; }
  void bounds(Decision& lower, Decision& upper) const;
  // Rotors near hover speed; tilt as fixed by the request, else `tilt_guess_rad`.
  Decision initial_guess(double tilt_guess_rad) const;

  // The state and inputs a decision vector stands for (actuators sitting at their commands).
  void assemble(const Decision& z, FullState& x, vehicle::Kp2Inputs& in) const;
  // All con:: values at z (size con::kMaxCount); `out` receives the model's telemetry at that point.
  void constraints(const Decision& z, double* g, vehicle::Kp2Outputs& out) const;
  double objective(const Decision& z) const;
  // The objective from a point's telemetry (no second model evaluation).
  double objective(const Decision& z, const vehicle::Kp2Outputs& at_z) const;
  void objective_gradient(const Decision& z, double* grad) const;

  const vehicle::Environment& environment() const { return env_; }
  const TrimRequest& request() const { return request_; }
  const vehicle::Kp2Model& model() const { return model_; }

 private:
  const vehicle::Kp2Model& model_;
  TrimRequest request_;
  vehicle::Environment env_;
  double omega_ref_;
  std::vector<int> active_;
};

}  // namespace vdt::trim::detail
