#include "messages.hpp"

namespace vdt::d2p_gateway {
namespace {

msg::Vector3 vec(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}
msg::Vector3 vec(const Eigen::Vector3f& v) { return vec(Eigen::Vector3d(v.cast<double>())); }

msg::FlightMode mode(d2p::FlightMode m) {
  switch (m) {
    case d2p::FlightMode::manual: return msg::FLIGHT_MODE_MANUAL;
    case d2p::FlightMode::hold: return msg::FLIGHT_MODE_HOLD;
    case d2p::FlightMode::takeoff: return msg::FLIGHT_MODE_TAKEOFF;
    case d2p::FlightMode::land: return msg::FLIGHT_MODE_LAND;
    case d2p::FlightMode::ret: return msg::FLIGHT_MODE_RETURN;
    case d2p::FlightMode::position: return msg::FLIGHT_MODE_POSITION;
    case d2p::FlightMode::velocity: return msg::FLIGHT_MODE_VELOCITY;
    case d2p::FlightMode::mission: return msg::FLIGHT_MODE_MISSION;
    case d2p::FlightMode::offboard: return msg::FLIGHT_MODE_OFFBOARD;
    case d2p::FlightMode::unknown: break;
  }
  return msg::FLIGHT_MODE_UNKNOWN;
}

msg::VtolPhase phase(d2p::VtolPhase p) {
  switch (p) {
    case d2p::VtolPhase::multicopter: return msg::VTOL_PHASE_MULTICOPTER;
    case d2p::VtolPhase::transition_to_fw: return msg::VTOL_PHASE_TRANSITION_TO_FW;
    case d2p::VtolPhase::fixed_wing: return msg::VTOL_PHASE_FIXED_WING;
    case d2p::VtolPhase::transition_to_mc: return msg::VTOL_PHASE_TRANSITION_TO_MC;
    case d2p::VtolPhase::undefined: break;
  }
  return msg::VTOL_PHASE_UNDEFINED;
}

msg::LandedState landed(d2p::LandedState l) {
  switch (l) {
    case d2p::LandedState::on_ground: return msg::LANDED_STATE_ON_GROUND;
    case d2p::LandedState::in_air: return msg::LANDED_STATE_IN_AIR;
    case d2p::LandedState::takeoff: return msg::LANDED_STATE_TAKEOFF;
    case d2p::LandedState::landing: return msg::LANDED_STATE_LANDING;
    case d2p::LandedState::undefined: break;
  }
  return msg::LANDED_STATE_UNDEFINED;
}

msg::EngagementState engagement(d2p::EngagementState s) {
  switch (s) {
    case d2p::EngagementState::disengaged: return msg::ENGAGEMENT_DISENGAGED;
    case d2p::EngagementState::streaming: return msg::ENGAGEMENT_STREAMING;
    case d2p::EngagementState::switching_offboard: return msg::ENGAGEMENT_SWITCHING_OFFBOARD;
    case d2p::EngagementState::arming: return msg::ENGAGEMENT_ARMING;
    case d2p::EngagementState::taking_off: return msg::ENGAGEMENT_TAKING_OFF;
    case d2p::EngagementState::engaged: return msg::ENGAGEMENT_ENGAGED;
    case d2p::EngagementState::holding: return msg::ENGAGEMENT_HOLDING;
    case d2p::EngagementState::disengaging: return msg::ENGAGEMENT_DISENGAGING;
  }
  return msg::ENGAGEMENT_DISENGAGED;
}

}  // namespace

d2p::TwinSample twin_sample(const msg::VehicleState& s) {
  d2p::TwinSample t;
  t.stamp_ns = s.stamp_ns();
  t.sequence = s.sequence_number();
  t.position_ned_m = {s.position_ned_m().x(), s.position_ned_m().y(), s.position_ned_m().z()};
  t.velocity_ned_mps = {s.velocity_ned_mps().x(), s.velocity_ned_mps().y(), s.velocity_ned_mps().z()};
  const auto& q = s.attitude();
  t.yaw_rad = d2p::yaw_of(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()));
  t.on_ground = s.landed_state() == msg::LANDED_STATE_ON_GROUND;
  return t;
}

msg::VehicleState vehicle_state(const std::string& vehicle_id, const d2p::AircraftState& a, std::uint32_t sequence,
                                msg::StateSource source) {
  msg::VehicleState s;
  s.vehicle_id(vehicle_id);
  s.source(source);
  s.sequence_number(sequence);
  s.stamp_ns(a.stamp_ns);
  s.sim_time_s(a.boot_time_s);
  msg::GeoOrigin o;
  o.latitude_rad(a.origin_latitude_rad);
  o.longitude_rad(a.origin_longitude_rad);
  o.altitude_amsl_m(a.origin_altitude_amsl_m);
  s.origin(o);
  s.position_ned_m(vec(a.position_ned_m));
  s.velocity_ned_mps(vec(a.velocity_ned_mps));
  msg::Quaternion q;
  q.w(a.attitude.w());
  q.x(a.attitude.x());
  q.y(a.attitude.y());
  q.z(a.attitude.z());
  s.attitude(q);
  s.body_rates_radps(vec(a.body_rates_radps));
  s.airspeed_mps(a.airspeed_mps);
  s.flight_mode(mode(a.flight_mode));
  s.vtol_phase(phase(a.vtol_phase));
  s.landed_state(landed(a.landed_state));
  s.armed(a.armed);
  msg::BatteryState b;
  b.voltage_v(a.battery_voltage_v);
  b.current_a(a.battery_current_a);
  b.state_of_charge(a.battery_state_of_charge);
  b.consumed_ah(a.battery_consumed_ah);
  s.battery(b);
  return s;
}

msg::ControlSetpoint control_setpoint(const std::string& vehicle_id, const d2p::Setpoint& sp, std::uint32_t sequence,
                                      std::int64_t sent_ns) {
  msg::ControlSetpoint c;
  c.vehicle_id(vehicle_id);
  c.sequence_number(sequence);
  c.stamp_ns(sent_ns);
  c.twin_stamp_ns(sp.twin_stamp_ns);
  c.coordinate_frame(sp.coordinate_frame);
  c.type_mask(sp.type_mask);
  c.position_ned_m(vec(sp.position_ned_m));
  c.velocity_ned_mps(vec(sp.velocity_ned_mps));
  c.acceleration_ned_mps2(vec(Eigen::Vector3d::Zero().eval()));
  c.yaw_rad(sp.yaw_rad);
  c.yaw_rate_radps(0.0);
  c.clamped(sp.clamped);
  return c;
}

msg::LinkStatus link_status(const std::string& vehicle_id, const std::string& endpoint, const d2p::LinkReport& r,
                            std::int64_t stamp_ns) {
  msg::LinkStatus s;
  s.vehicle_id(vehicle_id);
  s.stamp_ns(stamp_ns);
  s.endpoint(endpoint);
  s.link_up(r.link_up);
  s.engagement(engagement(r.engagement));
  s.aircraft_custom_mode(r.aircraft_custom_mode);
  s.aircraft_armed(r.aircraft_armed);
  s.setpoint_rate_hz(r.setpoint_rate_hz);
  s.setpoints_sent(r.setpoints_sent);
  s.setpoints_withheld(r.setpoints_withheld);
  s.telemetry_loss_ratio(r.telemetry_loss_ratio);
  s.round_trip_time_s(r.round_trip_time_s);
  s.twin_state_age_s(r.twin_state_age_s);
  s.sync_position_error_m(r.sync_position_error_m);
  s.sync_velocity_error_mps(r.sync_velocity_error_mps);
  s.mavlink_errors(r.mavlink_errors);
  return s;
}

std::uint64_t signing_rejections(const mavlink::ParserStats& ps) noexcept {
  return ps.unsigned_rejected + ps.bad_signature + ps.replay + ps.stale_stream + ps.stream_table_full;
}

void set_signing(msg::LinkStatus& s, bool enabled, const mavlink::ParserStats& ps) {
  s.signing_enabled(enabled);
  s.signing_unsigned_rejected(ps.unsigned_rejected);
  s.signing_bad_signature(ps.bad_signature);
  s.signing_replayed(ps.replay);
  s.signing_other_rejected(ps.stale_stream + ps.stream_table_full);
}

std::string signing_rejection_text(const mavlink::ParserStats& ps) {
  return std::to_string(signing_rejections(ps)) + " frames refused since start: " +
         std::to_string(ps.unsigned_rejected) + " unsigned, " + std::to_string(ps.bad_signature) +
         " bad signature, " + std::to_string(ps.replay) + " replayed, " +
         std::to_string(ps.stale_stream + ps.stream_table_full) + " other";
}

msg::Severity severity(d2p::EventSeverity s) {
  switch (s) {
    case d2p::EventSeverity::info: return msg::SEVERITY_INFO;
    case d2p::EventSeverity::warning: return msg::SEVERITY_WARNING;
    case d2p::EventSeverity::error: return msg::SEVERITY_ERROR;
    case d2p::EventSeverity::critical: return msg::SEVERITY_CRITICAL;
  }
  return msg::SEVERITY_INFO;
}

}  // namespace vdt::d2p_gateway
