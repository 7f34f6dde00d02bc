#include "vdt/d2p/telemetry.hpp"

#include <cmath>
#include <numbers>

#include "vdt/mavlink/messages.hpp"
#include "vdt/mavlink/px4_mode.hpp"

namespace vdt::d2p {
namespace {
namespace mav = vdt::mavlink;

constexpr double kDegE7ToRad = std::numbers::pi / 180.0 * 1e-7;
constexpr double kEarthRadiusM = 6378137.0;  // WGS-84 equatorial; flat-earth shift over metres only

VtolPhase phase_of(mav::MavVtolState s) {
  switch (s) {
    case mav::MavVtolState::mc: return VtolPhase::multicopter;
    case mav::MavVtolState::fw: return VtolPhase::fixed_wing;
    case mav::MavVtolState::transition_to_fw: return VtolPhase::transition_to_fw;
    case mav::MavVtolState::transition_to_mc: return VtolPhase::transition_to_mc;
    default: return VtolPhase::undefined;
  }
}

LandedState landed_of(mav::MavLandedState s) {
  switch (s) {
    case mav::MavLandedState::on_ground: return LandedState::on_ground;
    case mav::MavLandedState::in_air: return LandedState::in_air;
    case mav::MavLandedState::takeoff: return LandedState::takeoff;
    case mav::MavLandedState::landing: return LandedState::landing;
    default: return LandedState::undefined;
  }
}
}  // namespace

FlightMode flight_mode_of(std::uint32_t custom_mode) {
  const mav::Px4Mode m = mav::decode_px4_custom_mode(custom_mode);
  switch (m.main) {
    case mav::Px4MainMode::manual:
    case mav::Px4MainMode::altctl:
    case mav::Px4MainMode::acro:
    case mav::Px4MainMode::stabilized: return FlightMode::manual;
    case mav::Px4MainMode::posctl: return FlightMode::position;
    case mav::Px4MainMode::offboard: return FlightMode::offboard;
    case mav::Px4MainMode::auto_mode:
      switch (static_cast<mav::Px4AutoSubMode>(m.sub)) {
        case mav::Px4AutoSubMode::loiter: return FlightMode::hold;
        case mav::Px4AutoSubMode::takeoff:
        case mav::Px4AutoSubMode::vtol_takeoff: return FlightMode::takeoff;
        case mav::Px4AutoSubMode::land: return FlightMode::land;
        case mav::Px4AutoSubMode::rtl: return FlightMode::ret;
        case mav::Px4AutoSubMode::mission: return FlightMode::mission;
        default: return FlightMode::unknown;
      }
  }
  return FlightMode::unknown;
}

TelemetryDecoder::TelemetryDecoder(std::uint8_t aircraft_system, std::uint8_t aircraft_component)
    : system_(aircraft_system), component_(aircraft_component) {}

void TelemetryDecoder::origin_from(double lat_rad, double lon_rad, double alt_m, const Eigen::Vector3d& local_ned) {
  // The point (lat, lon, alt) sits at local_ned in the local frame; shift back to the frame's origin.
  state_.origin_latitude_rad = lat_rad - local_ned.x() / kEarthRadiusM;
  state_.origin_longitude_rad = lon_rad - local_ned.y() / (kEarthRadiusM * std::cos(lat_rad));
  state_.origin_altitude_amsl_m = alt_m + local_ned.z();
  state_.has_origin = true;
}

bool TelemetryDecoder::apply(const mavlink::Frame& frame, std::int64_t wall_ns) {
  if (!from_aircraft(frame) || !frame.crc_checked) return false;
  bool changed = true;
  if (auto p = mav::decode<mav::LocalPositionNed>(frame)) {
    state_.position_ned_m = {p->x, p->y, p->z};
    state_.velocity_ned_mps = {p->vx, p->vy, p->vz};
    state_.boot_time_s = p->time_boot_ms * 1e-3;
    state_.has_position = true;
  } else if (auto q = mav::decode<mav::AttitudeQuaternion>(frame)) {
    Eigen::Quaterniond att(q->q1, q->q2, q->q3, q->q4);
    if (att.norm() > 0.5) state_.attitude = att.normalized();
    state_.body_rates_radps = {q->rollspeed, q->pitchspeed, q->yawspeed};
    state_.boot_time_s = q->time_boot_ms * 1e-3;
    state_.has_attitude = true;
  } else if (auto hb = mav::decode<mav::Heartbeat>(frame)) {
    state_.custom_mode = hb->custom_mode;
    state_.base_mode = hb->base_mode;
    state_.armed = (hb->base_mode & mav::mode_flag::safety_armed) != 0;
    state_.flight_mode = (hb->base_mode & mav::mode_flag::custom_mode_enabled) != 0
                             ? flight_mode_of(hb->custom_mode)
                             : FlightMode::unknown;
    state_.has_heartbeat = true;
  } else if (auto es = mav::decode<mav::ExtendedSysState>(frame)) {
    state_.vtol_phase = phase_of(es->vtol_state);
    state_.landed_state = landed_of(es->landed_state);
  } else if (auto bs = mav::decode<mav::BatteryStatus>(frame)) {
    double mv = 0.0;
    for (auto v : bs->voltages)
      if (v != 0xFFFF) mv += v;
    for (auto v : bs->voltages_ext)
      if (v != 0 && v != 0xFFFF) mv += v;
    if (mv > 0.0) state_.battery_voltage_v = mv * 1e-3;
    if (bs->current_battery != -1) state_.battery_current_a = bs->current_battery * 1e-2;
    if (bs->current_consumed != -1) state_.battery_consumed_ah = bs->current_consumed * 1e-3;
    if (bs->battery_remaining >= 0) state_.battery_state_of_charge = bs->battery_remaining * 1e-2;
  } else if (auto ss = mav::decode<mav::SysStatus>(frame)) {
    if (ss->voltage_battery != 0xFFFF) state_.battery_voltage_v = ss->voltage_battery * 1e-3;
    if (ss->current_battery != -1) state_.battery_current_a = ss->current_battery * 1e-2;
    if (ss->battery_remaining >= 0) state_.battery_state_of_charge = ss->battery_remaining * 1e-2;
  } else if (auto hud = mav::decode<mav::VfrHud>(frame)) {
    state_.airspeed_mps = hud->airspeed;
  } else if (auto home = mav::decode<mav::HomePosition>(frame)) {
    origin_from(home->latitude * kDegE7ToRad, home->longitude * kDegE7ToRad, home->altitude * 1e-3,
                {home->x, home->y, home->z});
    origin_from_home_ = true;
  } else if (auto g = mav::decode<mav::GlobalPositionInt>(frame)) {
    if (origin_from_home_ || !state_.has_position) return false;
    origin_from(g->lat * kDegE7ToRad, g->lon * kDegE7ToRad, g->alt * 1e-3, state_.position_ned_m);
  } else {
    changed = false;
  }
  if (changed) state_.stamp_ns = wall_ns;
  return changed;
}

}  // namespace vdt::d2p
