#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>

#include "vdt/dynamics/atmosphere.hpp"
#include "vdt/dynamics/cvode_integrator.hpp"
#include "vdt/dynamics/integrator.hpp"
#include "vdt/dynamics/wind.hpp"
#include "vdt/vehicle/kp2_model.hpp"

namespace vdt::vehicle {

enum class IntegratorKind { kCvode, kRk4 };

struct SimulatorOptions {
  IntegratorKind integrator = IntegratorKind::kCvode;
  // CVODE: Adams / functional iteration. The tolerances are per state (cvode_tolerances()) because the states
  // have different scales (m, rad, rad/s of rotors, SOC, volts); rtol applies to all.
  double relative_tolerance = 1e-6;
  // Largest CVODE step near the ground (contact modes ~22-26 rad/s) and in flight (docs/DYNAMICS.md).
  double ground_max_step_s = 0.01;
  double flight_max_step_s = 0.05;
  // The ground step limit applies while the lowest gear point is within this height of the ground.
  double ground_proximity_m = 0.5;
  bool stop_at_frame = true;  // CVODE stop time at each frame end (zero-order hold exact)
  // With stop_at_frame: a frame whose inputs and wind equal the previous frame's (and that is not near the
  // ground, where the friction anchors move between frames) is integrated without a stop time, CVODE stepping
  // past the frame end and interpolating back. If the next frame then changes something, CVODE restarts
  // from the interpolated state at the frame boundary, so the zero-order hold stays exact; held commands
  // (open loop, a controller holding its output) cost far fewer steps.
  bool interpolate_held_frames = true;
  // The atmosphere is expanded to first order about the altitude where it was last evaluated
  // (Environment::density_at) and re-evaluated after this much altitude change: the neglected curvature is
  // ~(dz / 10 km)^2 / 2, 5e-9 relative at 1 m, and the air stays continuous within and across frames.
  double atmosphere_refresh_m = 1.0;
  double rk4_step_s = 0.002;
  dynamics::AtmosphereOptions atmosphere{};
  std::optional<dynamics::WindOptions> wind{};
};

// Per-state absolute tolerances for CVODE: position 1e-6 m, velocity 1e-7 m/s, quaternion 1e-9, rates 1e-8
// rad/s, tilts and surfaces 1e-8 rad, rotor speeds 1e-5 rad/s, SOC 1e-9, RC voltage 1e-7 V.
Eigen::VectorXd cvode_tolerances();

// Owns a Kp2Model and its integrator and steps frames with zero-order-hold inputs and environment. Between
// frames it updates the ground-contact anchors, refreshes the atmosphere and wind for the next frame and
// switches the CVODE step limit between ground and flight. Not copyable or movable: the integrator's callback
// refers to it.
class Simulator {
 public:
  Simulator(Kp2Model model, const Eigen::VectorXd& x0, SimulatorOptions options = {}, double t0 = 0.0);
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  void set_inputs(const Kp2Inputs& inputs) { inputs_ = inputs; }
  const Kp2Inputs& inputs() const { return inputs_; }

  // Advances one frame of length dt (> 0) with the current inputs.
  void step(double dt);
  // Re-positions the vehicle: new state (size 25), ground anchors put under the gear points, integrator
  // restarted.
  void reset(const Eigen::VectorXd& x);
  void reset(double t, const Eigen::VectorXd& x);

  double time() const { return integrator_->time(); }
  dynamics::ConstStateView state() const { return integrator_->state(); }
  // Telemetry at the current state, inputs and environment (one derivative evaluation).
  const Kp2Outputs& outputs();
  const Environment& environment() const { return env_; }
  long rhs_evaluations() const { return integrator_->rhs_evaluations(); }
  std::optional<dynamics::CvodeStats> cvode_stats() const;

  Kp2Model& model() { return model_; }
  const Kp2Model& model() const { return model_; }
  const SimulatorOptions& options() const { return options_; }

 private:
  void refresh_environment(double dt);
  bool near_ground(dynamics::ConstStateView x) const;
  void apply_step_limit(bool force);

  Kp2Model model_;
  SimulatorOptions options_;
  dynamics::Atmosphere atmosphere_;
  std::optional<dynamics::WindField> wind_;
  Kp2Inputs inputs_{};
  Environment env_{};
  Kp2Outputs scratch_{};  // written by the RHS, never read back: no allocation per call
  Kp2Outputs telemetry_{};
  std::unique_ptr<dynamics::Integrator> integrator_;
  dynamics::CvodeIntegrator* cvode_ = nullptr;  // non-owning view of integrator_ when it is CVODE
  bool ground_mode_ = true;
  // What the previous frame held (for interpolate_held_frames).
  bool have_held_ = false;
  Kp2Inputs held_inputs_{};
  Eigen::Vector3d held_wind_ = Eigen::Vector3d::Zero(), held_wind_rate_ = Eigen::Vector3d::Zero();
  bool atmosphere_valid_ = false;
};

}  // namespace vdt::vehicle
