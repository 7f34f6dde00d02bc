#include "vdt/twin/mission.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/twin/twin.hpp"

namespace vdt::twin {
namespace {

msg::OperatorCommand command(msg::CommandKind kind, std::uint32_t sequence) {
  msg::OperatorCommand c;
  c.vehicle_id("kp2-mission");
  c.operator_id("mission");
  c.sequence_number(sequence);
  c.kind(kind);
  return c;
}

}  // namespace

std::string_view name(MissionPhase p) noexcept {
  switch (p) {
    case MissionPhase::kTakeoff: return "takeoff-climb";
    case MissionPhase::kFrontTransition: return "front transition";
    case MissionPhase::kCruise: return "cruise";
    case MissionPhase::kBackTransition: return "back transition";
    case MissionPhase::kLanding: return "descent-landing";
    case MissionPhase::kLanded: return "landed";
    case MissionPhase::kFailed: return "failed";
  }
  return "?";
}

MissionResult fly_mission(std::shared_ptr<const aero::AeroDb> aerodb, const std::string& label,
                          const control::ControlGains& gains, const MissionPlan& plan) {
  TwinConfig config;
  config.id = "kp2-mission";
  const std::string version = aerodb->info().id + "@" + aerodb->info().version;
  Twin twin(config, std::move(aerodb), gains, version);
  MissionResult r;
  r.label = label;
  const double dt = 1.0 / plan.control_rate_hz;
  const int per_sample = std::max(1, static_cast<int>(std::lround(plan.sample_period_s / dt)));
  MissionPhase phase = MissionPhase::kTakeoff;
  double phase_start = 0.0;
  std::uint32_t sequence = 0;
  msg::VehicleState s;
  auto begin = [&](MissionPhase next, double t) {
    phase = next;
    phase_start = t;
    r.phase_start_s.push_back(t);
  };
  auto apply = [&](msg::OperatorCommand c) {
    if (auto why = twin.apply(c)) {
      r.failure = std::string(name(phase)) + ": " + *why;
      phase = MissionPhase::kFailed;
    }
  };
  auto takeoff = command(msg::COMMAND_KIND_TAKEOFF, ++sequence);
  takeoff.takeoff_altitude_m(plan.takeoff_altitude_m);
  begin(MissionPhase::kTakeoff, 0.0);
  apply(takeoff);
  for (long step = 0; phase != MissionPhase::kLanded && phase != MissionPhase::kFailed; ++step) {
    twin.step(dt);
    const double t = static_cast<double>(step + 1) * dt;
    if ((step + 1) % per_sample != 0) continue;
    twin.fill(s, 0, 0);
    const double altitude = -s.position_ned_m().z();
    const auto& q = s.attitude();
    const double pitch = std::asin(std::clamp(2.0 * (q.w() * q.y() - q.z() * q.x()), -1.0, 1.0));
    const auto& out = twin.outputs();
    r.samples.push_back({t, altitude, pitch, s.airspeed_mps(), out.aero_moment_body.y(), s.position_ned_m().x(), phase});
    const bool airborne_phase = phase == MissionPhase::kFrontTransition || phase == MissionPhase::kCruise ||
                                phase == MissionPhase::kBackTransition;
    if (!std::isfinite(altitude) || altitude < -5.0 || (airborne_phase && altitude < 1.0)) {
      r.failure = std::string(name(phase)) + ": the twin hit the ground or left the envelope (altitude " +
                  std::to_string(altitude) + " m at " + std::to_string(t) + " s)";
      phase = MissionPhase::kFailed;
      break;
    }
    const auto vtol = twin.autopilot().vtol_state;
    switch (phase) {
      case MissionPhase::kTakeoff:
        // The autopilot ends a take-off in Hold; a transition is accepted from there.
        if (twin.autopilot().mode == control::FlightMode::kHold && altitude >= 0.9 * plan.takeoff_altitude_m) {
          begin(MissionPhase::kFrontTransition, t);
          apply(command(msg::COMMAND_KIND_TRANSITION_FW, ++sequence));
        }
        break;
      case MissionPhase::kFrontTransition:
        if (vtol == control::VtolState::kFixedWing) {
          begin(MissionPhase::kCruise, t);
          auto w = command(msg::COMMAND_KIND_WAYPOINTS, ++sequence);
          for (const auto& p : plan.cruise_waypoints_ned) {
            msg::Vector3 v;
            v.x(p[0]);
            v.y(p[1]);
            v.z(p[2]);
            w.waypoints_ned_m().push_back(v);
          }
          w.speed_mps(plan.cruise_speed_mps);
          apply(w);
        }
        break;
      case MissionPhase::kCruise: {
        const auto& last = plan.cruise_waypoints_ned.back();
        if (std::hypot(s.position_ned_m().x() - last[0], s.position_ned_m().y() - last[1]) < plan.waypoint_reached_m) {
          begin(MissionPhase::kBackTransition, t);
          apply(command(msg::COMMAND_KIND_TRANSITION_MC, ++sequence));
        }
        break;
      }
      case MissionPhase::kBackTransition:
        if (vtol == control::VtolState::kMultirotor) {
          begin(MissionPhase::kLanding, t);
          apply(command(msg::COMMAND_KIND_LAND, ++sequence));
        }
        break;
      case MissionPhase::kLanding:
        if (twin.on_ground()) begin(MissionPhase::kLanded, t);
        break;
      case MissionPhase::kLanded:
      case MissionPhase::kFailed: break;
    }
    if (phase != MissionPhase::kLanded && phase != MissionPhase::kFailed && t - phase_start > plan.phase_timeout_s) {
      r.failure = std::string(name(phase)) + " did not end within " + std::to_string(plan.phase_timeout_s) + " s";
      phase = MissionPhase::kFailed;
    }
  }
  r.end = phase;
  return r;
}

}  // namespace vdt::twin
