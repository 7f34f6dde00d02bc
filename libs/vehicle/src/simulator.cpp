#include "vdt/vehicle/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "vdt/dynamics/quaternion.hpp"
#include "vdt/dynamics/rk4_integrator.hpp"
#include "vdt/vehicle/errors.hpp"

namespace vdt::vehicle {

Eigen::VectorXd cvode_tolerances() {
  Eigen::VectorXd tol(layout::kSize);
  tol.segment(0, 3).setConstant(1e-6);
  tol.segment(layout::kVelocity, 3).setConstant(1e-7);
  tol.segment(layout::kQuaternion, 4).setConstant(1e-9);
  tol.segment(layout::kRate, 3).setConstant(1e-8);
  tol.segment(layout::tilt(0), 2).setConstant(1e-8);
  tol.segment(layout::omega(0), 4).setConstant(1e-5);
  tol[layout::kSoc] = 1e-9;
  tol[layout::kRcVoltage] = 1e-7;
  tol.segment(layout::kSurfaces, propulsion::ControlSurfaceSystem::kStates).setConstant(1e-8);
  return tol;
}

Simulator::Simulator(Kp2Model model, const Eigen::VectorXd& x0, SimulatorOptions options, double t0)
    : model_(std::move(model)), options_(std::move(options)), atmosphere_(options_.atmosphere) {
  if (x0.size() != layout::kSize) {
    throw VehicleParameterError("simulator initial state size", std::to_string(x0.size()),
                                "must be " + std::to_string(layout::kSize));
  }
  if (options_.wind) wind_.emplace(*options_.wind);
  model_.contact().reset_anchors(std::span<const double>(x0.data(), dynamics::rb::kSize));

  dynamics::Derivative f = [this](double, dynamics::ConstStateView x, dynamics::StateView xdot) {
    model_.derivative(Kp2Model::ConstState(x.data(), layout::kSize), inputs_, env_,
                      Kp2Model::State(xdot.data(), layout::kSize), scratch_);
  };
  if (options_.integrator == IntegratorKind::kCvode) {
    dynamics::CvodeOptions cv;
    cv.relative_tolerance = options_.relative_tolerance;
    cv.absolute_tolerances = cvode_tolerances();
    cv.stop_at_target = options_.stop_at_frame;
    ground_mode_ = near_ground(dynamics::ConstStateView(x0.data(), x0.size()));
    cv.max_step = ground_mode_ ? options_.ground_max_step_s : options_.flight_max_step_s;
    auto cvode = std::make_unique<dynamics::CvodeIntegrator>(std::move(f), t0, x0, cv);
    cvode_ = cvode.get();
    integrator_ = std::move(cvode);
  } else {
    integrator_ = std::make_unique<dynamics::Rk4Integrator>(std::move(f), t0, x0, options_.rk4_step_s);
  }
  refresh_environment(0.0);
}

bool Simulator::near_ground(dynamics::ConstStateView x) const {
  const Eigen::Matrix3d r = dynamics::body_to_ned(x.data() + layout::kQuaternion);
  const double ground = model_.contact().options().ground_z_ned;
  double lowest_clearance = 1e300;
  for (const auto& p : model_.contact().options().points_body) {
    lowest_clearance = std::min(lowest_clearance, ground - (x[2] + r.row(2).dot(p)));
  }
  return lowest_clearance < options_.ground_proximity_m;
}

void Simulator::refresh_environment(double dt) {
  const auto x = integrator_->state();
  if (!atmosphere_valid_ || !(std::fabs(x[2] - env_.reference_z_ned) <= options_.atmosphere_refresh_m)) {
    // Central differences over +-0.5 m: exact for the linear temperature profile to O(h^2 / H^2) ~ 1e-9.
    constexpr double kHalf = 0.5;
    const dynamics::AtmosphereState air = atmosphere_.at_ned_z(x[2]);
    const dynamics::AtmosphereState above = atmosphere_.at_ned_z(x[2] - kHalf);
    const dynamics::AtmosphereState below = atmosphere_.at_ned_z(x[2] + kHalf);
    env_.reference_z_ned = x[2];
    env_.density_kgm3 = air.density;
    env_.speed_of_sound_mps = air.speed_of_sound;
    env_.density_gradient_kgm4 = (below.density - above.density) / (2.0 * kHalf);
    env_.speed_of_sound_gradient_1ps = (below.speed_of_sound - above.speed_of_sound) / (2.0 * kHalf);
    atmosphere_valid_ = true;
  }
  if (wind_) {
    const double height_agl = model_.contact().options().ground_z_ned - x[2];
    // The turbulence scales need only an approximate airspeed: the ground speed of the last frame end.
    const double airspeed = Eigen::Vector3d(x[3], x[4], x[5]).norm();
    if (dt > 0.0) wind_->advance_turbulence(dt, std::max(height_agl, 0.0), airspeed);
    const dynamics::WindSample w = wind_->sample(integrator_->time());
    env_.wind_ned_mps = w.velocity_ned;
    env_.wind_rate_body = w.angular_rate;
  }
}

void Simulator::apply_step_limit(bool force) {
  if (!cvode_) return;
  const bool ground = near_ground(integrator_->state());
  if (force || ground != ground_mode_) {
    ground_mode_ = ground;
    cvode_->set_max_step(ground ? options_.ground_max_step_s : options_.flight_max_step_s);
  }
}

void Simulator::step(double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    throw VehicleParameterError("simulator frame dt", std::to_string(dt), "must be positive and finite");
  }
  if (cvode_ && options_.stop_at_frame) {
    // The atmosphere is continuous in altitude (refresh_environment), so only commands and wind count as a
    // change of what the frame holds.
    const bool held =
        options_.interpolate_held_frames && have_held_ && !ground_mode_ &&
        inputs_.throttle == held_inputs_.throttle && inputs_.tilt_rad == held_inputs_.tilt_rad &&
        inputs_.aileron_rad == held_inputs_.aileron_rad &&
        inputs_.elevator_rad == held_inputs_.elevator_rad && inputs_.rudder_rad == held_inputs_.rudder_rad &&
        env_.wind_ned_mps == held_wind_ && env_.wind_rate_body == held_wind_rate_;
    // The last frame stepped past its end with the old values: restart there so the new ones start exactly
    // at the frame boundary.
    if (!held && cvode_->solver_ahead()) cvode_->restart_at_current_time();
    cvode_->set_stop_at_target(!held);
    held_inputs_ = inputs_;
    held_wind_ = env_.wind_ned_mps;
    held_wind_rate_ = env_.wind_rate_body;
    have_held_ = true;
  }
  integrator_->advance_to(integrator_->time() + dt);
  model_.contact().update_anchors(std::span<const double>(integrator_->state().data(), dynamics::rb::kSize));
  apply_step_limit(false);
  refresh_environment(dt);
}

void Simulator::reset(const Eigen::VectorXd& x) {
  reset(integrator_->time(), x);
}

void Simulator::reset(double t, const Eigen::VectorXd& x) {
  if (x.size() != layout::kSize) {
    throw VehicleParameterError("simulator reset state size", std::to_string(x.size()),
                                "must be " + std::to_string(layout::kSize));
  }
  model_.contact().reset_anchors(std::span<const double>(x.data(), dynamics::rb::kSize));
  integrator_->reinit(t, x);
  have_held_ = false;
  atmosphere_valid_ = false;
  apply_step_limit(true);
  refresh_environment(0.0);
}

const Kp2Outputs& Simulator::outputs() {
  const auto x = integrator_->state();
  Eigen::Matrix<double, layout::kSize, 1> xdot;
  model_.derivative(Kp2Model::ConstState(x.data(), layout::kSize), inputs_, env_,
                    Kp2Model::State(xdot.data(), layout::kSize), telemetry_);
  return telemetry_;
}

std::optional<dynamics::CvodeStats> Simulator::cvode_stats() const {
  if (!cvode_) return std::nullopt;
  return cvode_->stats();
}

}  // namespace vdt::vehicle
