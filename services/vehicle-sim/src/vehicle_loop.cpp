#include "vehicle_loop.hpp"

#include "vdt/vehicle/aerodb_location.hpp"
#include "vdt/vehicle/state_layout.hpp"

namespace vdt::vehicle_sim {

namespace {

// The AeroDB is read-only and shared by every aircraft of the process (loading it takes a good half second).
std::unique_ptr<vehicle::Simulator> make_simulator(const VehicleSimConfig& c, const vehicle::Kp2Parameters& params,
                                                   std::shared_ptr<const aero::AeroDb> aerodb) {
  vehicle::Kp2Model model(params, aerodb ? std::move(aerodb) : vehicle::load_default_kp2_aerodb());
  dynamics::RigidBodyState body = model.resting_on_ground(0.0);
  body.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(c.initial_heading_rad, Eigen::Vector3d::UnitZ()));
  body.position_ned.x() = c.initial_position_ned.x();  // an instance's spawn point in the shared local frame
  body.position_ned.y() = c.initial_position_ned.y();
  const Eigen::VectorXd x0 = model.make_state(body, c.initial_soc, std::numbers::pi / 2);
  vehicle::SimulatorOptions options;
  if (c.wind.turbulence || c.wind.steady_ned.norm() > 0.0) options.wind = c.wind;
  return std::make_unique<vehicle::Simulator>(std::move(model), x0, options);
}

}  // namespace

VehicleLoop::VehicleLoop(const VehicleSimConfig& config, const vehicle::Kp2Parameters& params,
                         const control::ControlGains& gains, const std::optional<px4sim::SigningOptions>& signing,
                         std::size_t links, std::shared_ptr<const aero::AeroDb> aerodb)
    : config_(config),
      dt_(1.0 / config.physics_rate_hz),
      sim_(make_simulator(config, params, std::move(aerodb))),
      autopilot_(px4sim::gains_with_limits(gains, config.px4), params.propulsion),
      commander_(config.px4, autopilot_),
      noise_(config.noise),
      actuators_(config.actuator_delay_s) {
  for (std::size_t i = 0; i < std::max<std::size_t>(links, 1); ++i) {
    links_.push_back(std::make_unique<Link>(commander_, signing, config.telemetry_latency_s));
  }
  if (config.signing_trusted_gcs && links_.size() > 1) links_[1]->node.set_trusted_link(true);  // link 1: GCS
}

control::VehicleState VehicleLoop::truth() {
  const auto x = sim_->state();
  return control::state_from_simulation(sim_->time(), std::span<const double>(x.data(), x.size()), sim_->outputs());
}

void VehicleLoop::receive(std::size_t link, std::span<const std::uint8_t> datagram) {
  Link& l = *links_.at(link);
  l.node.receive(datagram, time_s_, l.pending);
}

void VehicleLoop::step() {
  // The autopilot sees the truth (a perfect estimator); the ground sees the noisy telemetry.
  const control::VehicleState s = truth();
  actuators_.push(time_s_, commander_.update(s, dt_, time_s_));
  if (auto in = actuators_.latest_due(time_s_)) sim_->set_inputs(*in);
  sim_->step(dt_);
  time_s_ += dt_;

  const auto x = sim_->state();
  const double soc = x[vehicle::layout::kPropulsion + propulsion::PropulsionSystem::kSoc];
  const control::VehicleState now = truth();
  const px4sim::VehicleSnapshot measured =
      noise_.apply(px4sim::snapshot_from_state(now, soc, sim_->outputs().propulsion.battery.current_a));
  // Status texts and reached mission items go to every link, as PX4 sends them on all its instances.
  const px4sim::Announcements news = commander_.take_announcements();
  for (auto& l : links_) {
    l->node.emit(time_s_, measured, news, l->pending);
    for (mavlink::Frame& f : l->pending) l->delay.push(time_s_, f);
    l->pending.clear();
  }
}

std::vector<mavlink::Frame> VehicleLoop::take_outgoing(std::size_t link) {
  Link& l = *links_.at(link);
  std::vector<mavlink::Frame> out;
  // Replies produced by receive() since the last step leave with the same latency as telemetry.
  for (mavlink::Frame& f : l.pending) l.delay.push(time_s_, f);
  l.pending.clear();
  while (auto f = l.delay.pop_due(time_s_)) out.push_back(*f);
  return out;
}

}  // namespace vdt::vehicle_sim
