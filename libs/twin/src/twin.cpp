#include "vdt/twin/twin.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

#include "vdt/control/vehicle_state.hpp"
#include "vdt/control/vtol_transition.hpp"
#include "vdt/vehicle/state_layout.hpp"

namespace vdt::twin {
namespace {

vehicle::Simulator make_sim(const TwinConfig& c, std::shared_ptr<const aero::AeroDb> aerodb) {
  vehicle::Kp2Model model(c.parameters, std::move(aerodb));
  auto body = model.resting_on_ground(c.start_ned.z());
  body.position_ned.x() = c.start_ned.x();
  body.position_ned.y() = c.start_ned.y();
  body.attitude = Eigen::AngleAxisd(c.yaw_rad, Eigen::Vector3d::UnitZ()) * body.attitude;
  Eigen::VectorXd x0 = model.make_state(body, 1.0, std::numbers::pi / 2);
  return vehicle::Simulator(std::move(model), x0);
}

msg::Vector3 v3(const Eigen::Vector3d& v) {
  msg::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

Eigen::Vector3d e3(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

msg::FlightMode to_msg(control::FlightMode m) {
  switch (m) {
    case control::FlightMode::kHold: return msg::FLIGHT_MODE_HOLD;
    case control::FlightMode::kTakeoff: return msg::FLIGHT_MODE_TAKEOFF;
    case control::FlightMode::kLand: return msg::FLIGHT_MODE_LAND;
    case control::FlightMode::kVelocity: return msg::FLIGHT_MODE_VELOCITY;
    case control::FlightMode::kPosition: return msg::FLIGHT_MODE_POSITION;
    case control::FlightMode::kWaypoints: return msg::FLIGHT_MODE_MISSION;
    case control::FlightMode::kOffboard: return msg::FLIGHT_MODE_OFFBOARD;
  }
  return msg::FLIGHT_MODE_UNKNOWN;
}

msg::VtolPhase to_msg(control::VtolState s) {
  switch (s) {
    case control::VtolState::kMultirotor: return msg::VTOL_PHASE_MULTICOPTER;
    case control::VtolState::kTransitionToFw: return msg::VTOL_PHASE_TRANSITION_TO_FW;
    case control::VtolState::kFixedWing: return msg::VTOL_PHASE_FIXED_WING;
    case control::VtolState::kTransitionToMc: return msg::VTOL_PHASE_TRANSITION_TO_MC;
  }
  return msg::VTOL_PHASE_UNDEFINED;
}

}  // namespace

Twin::Twin(const TwinConfig& config, std::shared_ptr<const aero::AeroDb> aerodb, const control::ControlGains& gains,
           std::string aerodb_version)
    : config_(config),
      aerodb_version_(std::move(aerodb_version)),
      sim_(make_sim(config, std::move(aerodb))),
      fc_(gains, sim_.model().params().propulsion),
      surfaces_(sim_.model().params().surfaces) {}

control::VehicleState Twin::estimate() {
  const auto x = sim_.state();
  return control::state_from_simulation(sim_.time(), std::span<const double>(x.data(), static_cast<size_t>(x.size())),
                                        sim_.outputs());
}

std::optional<std::string> Twin::apply(const msg::OperatorCommand& c) {
  try {
    switch (c.kind()) {
      case msg::COMMAND_KIND_HOLD: fc_.hold(); break;
      case msg::COMMAND_KIND_VELOCITY: {
        control::VelocityCommand v;
        v.velocity_ned = e3(c.velocity_ned_mps());
        if (c.yaw_mode() == msg::YAW_MODE_ANGLE) v.yaw_rad = c.yaw_rad();
        if (c.yaw_mode() == msg::YAW_MODE_RATE) v.yaw_rate_rad_s = c.yaw_rate_radps();
        fc_.set_velocity(v);
        break;
      }
      case msg::COMMAND_KIND_POSITION: {
        control::PositionCommand p;
        p.position_ned = e3(c.position_ned_m());
        if (c.speed_mps() > 0) p.speed_mps = c.speed_mps();
        if (c.yaw_mode() == msg::YAW_MODE_ANGLE) p.yaw_rad = c.yaw_rad();
        fc_.go_to(p);
        break;
      }
      case msg::COMMAND_KIND_WAYPOINTS: {
        control::WaypointCommand w;
        for (const auto& p : c.waypoints_ned_m()) w.waypoints_ned.push_back(e3(p));
        if (c.speed_mps() > 0) w.speed_mps = c.speed_mps();
        fc_.follow_waypoints(w);
        break;
      }
      case msg::COMMAND_KIND_TAKEOFF:
        if (!fc_.armed() && !fc_.arm()) return "cannot arm: the vehicle is not on the ground";
        fc_.takeoff(c.takeoff_altitude_m());
        break;
      case msg::COMMAND_KIND_LAND: fc_.land(); break;
      case msg::COMMAND_KIND_TRANSITION_FW:
        if (!fc_.transition_to_fw())
          return "front transition refused: the vehicle must be airborne in multicopter mode, not in Takeoff or Land";
        break;
      case msg::COMMAND_KIND_TRANSITION_MC:
        if (!fc_.transition_to_mc()) return "back transition refused: the vehicle is not in fixed-wing flight";
        break;
    }
  } catch (const std::exception& e) {
    return std::string("refused by the autopilot: ") + e.what();
  }
  return std::nullopt;
}

void Twin::reanchor(const msg::VehicleState& a) {
  const auto x = sim_.state();
  Eigen::VectorXd next(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) next[i] = x[static_cast<size_t>(i)];
  dynamics::RigidBodyState body;
  body.position_ned = e3(a.position_ned_m());
  body.attitude = Eigen::Quaterniond(a.attitude().w(), a.attitude().x(), a.attitude().y(), a.attitude().z()).normalized();
  body.velocity_body = body.attitude.conjugate() * e3(a.velocity_ned_mps());
  body.rate_body = e3(a.body_rates_radps());
  body.pack(std::span<double>(next.data(), 13));
  sim_.reset(sim_.time(), next);
  if (fc_.armed()) fc_.hold();
}

void Twin::swap_aerodb(std::shared_ptr<const aero::AeroDb> aerodb, std::string aerodb_version) {
  auto& model = sim_.model();
  model.set_aerodb(std::move(aerodb));
  aerodb_version_ = std::move(aerodb_version);
  const auto x = sim_.state();
  Eigen::VectorXd next(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) next[i] = x[static_cast<size_t>(i)];
  if (on_ground()) {
    const auto now = dynamics::RigidBodyState::unpack(std::span<const double>(next.data(), 13));
    auto rest = model.resting_on_ground(now.position_ned.z() - model.resting_on_ground(0.0).position_ned.z());
    rest.position_ned.x() = now.position_ned.x();
    rest.position_ned.y() = now.position_ned.y();
    const double yaw = std::atan2(2.0 * (now.attitude.w() * now.attitude.z() + now.attitude.x() * now.attitude.y()),
                                  1.0 - 2.0 * (now.attitude.y() * now.attitude.y() + now.attitude.z() * now.attitude.z()));
    rest.attitude = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * rest.attitude;
    rest.pack(std::span<double>(next.data(), 13));
  }
  sim_.reset(sim_.time(), next);
}

void Twin::step(double dt) {
  const auto s = estimate();
  sim_.set_inputs(fc_.update(s, dt));
  sim_.step(dt);
  const Eigen::Vector3d v = estimate().velocity_ned;
  acceleration_ = (v - last_velocity_) / dt;
  last_velocity_ = v;
}

void Twin::fill(msg::VehicleState& out, int64_t stamp_ns, uint32_t sequence) {
  const auto s = estimate();
  const auto& o = sim_.outputs();
  const auto& status = fc_.status();
  out.vehicle_id(config_.id);
  out.source(msg::STATE_SOURCE_TWIN);
  out.sequence_number(sequence);
  out.stamp_ns(stamp_ns);
  out.sim_time_s(sim_.time());
  out.origin().latitude_rad(config_.latitude_rad);
  out.origin().longitude_rad(config_.longitude_rad);
  out.origin().altitude_amsl_m(config_.altitude_amsl_m);
  out.position_ned_m(v3(s.position_ned));
  out.velocity_ned_mps(v3(s.velocity_ned));
  out.acceleration_ned_mps2(v3(acceleration_));
  out.attitude().w(s.attitude.w());
  out.attitude().x(s.attitude.x());
  out.attitude().y(s.attitude.y());
  out.attitude().z(s.attitude.z());
  out.body_rates_radps(v3(s.body_rate));
  out.airspeed_mps(o.airspeed_mps);
  out.alpha_rad(o.alpha_rad);
  out.beta_rad(o.beta_rad);
  out.front_tilt_rad(0.5 * (o.propulsion.tilt_rad[0] + o.propulsion.tilt_rad[1]));
  out.flight_mode(to_msg(status.mode));
  out.vtol_phase(to_msg(status.vtol_state));
  out.landed_state(fc_.landed() ? msg::LANDED_STATE_ON_GROUND : msg::LANDED_STATE_IN_AIR);
  out.armed(fc_.armed());
  const auto& in = sim_.inputs();
  for (size_t i = 0; i < 4; ++i) out.actuators().rotor_throttle()[i] = in.throttle[i];
  out.actuators().front_tilt_cmd_rad(0.5 * (in.tilt_rad[0] + in.tilt_rad[1]));
  out.actuators().aileron_rad(in.aileron_rad);
  const auto mixed = surfaces_.ruddervatorMixer().mix({in.elevator_rad, in.rudder_rad}).surfaces;
  out.actuators().ruddervator_left_rad(mixed.left_rad);
  out.actuators().ruddervator_right_rad(mixed.right_rad);
  out.force_body_n(v3(o.total_force_body));
  out.moment_body_nm(v3(o.total_moment_body));
  out.battery().voltage_v(o.propulsion.battery.terminal_v);
  out.battery().current_a(o.propulsion.battery.current_a);
  out.battery().state_of_charge(sim_.state()[vehicle::layout::kSoc]);
  out.aerodb_version(aerodb_version_);
}

}  // namespace vdt::twin
