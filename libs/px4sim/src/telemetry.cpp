#include "vdt/px4sim/telemetry.hpp"

#include <cmath>

#include "vdt/mavlink/messages.hpp"

namespace vdt::px4sim {

namespace ml = vdt::mavlink;

VehicleSnapshot snapshot_from_state(const control::VehicleState& s, double state_of_charge,
                                    double battery_current_a) {
  VehicleSnapshot v;
  v.time_s = s.time_s;
  v.position_ned = s.position_ned;
  v.velocity_ned = s.velocity_ned;
  v.attitude = s.attitude;
  v.body_rate = s.body_rate;
  v.airspeed_mps = s.airspeed();
  v.battery_voltage_v = std::isfinite(s.battery_voltage_v) ? s.battery_voltage_v : 0.0;
  v.battery_current_a = battery_current_a;
  v.state_of_charge = state_of_charge;
  return v;
}

TelemetryRates::TelemetryRates() {
  const auto add = [this](std::uint32_t id, double hz) {
    const double s = 1.0 / hz;
    streams_[id] = Stream{s, s, 0.0};
  };
  add(ml::Heartbeat::kId, 1.0);
  add(ml::SysStatus::kId, 5.0);
  add(ml::SystemTime::kId, 1.0);
  add(ml::BatteryStatus::kId, 1.0);
  add(ml::ExtendedSysState::kId, 5.0);
  add(ml::Attitude::kId, 50.0);
  add(ml::AttitudeQuaternion::kId, 50.0);
  add(ml::LocalPositionNed::kId, 30.0);
  add(ml::GlobalPositionInt::kId, 50.0);
  add(ml::PositionTargetLocalNed::kId, 10.0);
  add(ml::VfrHud::kId, 10.0);
  add(ml::HomePosition::kId, 0.5);
  add(ml::MissionCurrent::kId, 1.0);  // PX4 streams it on every link so a ground station sees mission progress
}

bool TelemetryRates::set_interval(std::uint32_t msgid, double interval_us) {
  auto it = streams_.find(msgid);
  if (it == streams_.end() || !std::isfinite(interval_us) || interval_us < -1.0) return false;
  Stream& s = it->second;
  if (interval_us == -1.0) {
    s.interval_s = 0.0;
  } else if (interval_us == 0.0) {
    s.interval_s = s.default_s;
  } else if (interval_us > 0.0) {
    s.interval_s = interval_us * 1e-6;
  } else {
    return false;
  }
  s.next_s = 0.0;  // start at once at the new rate
  return true;
}

std::optional<double> TelemetryRates::interval_s(std::uint32_t msgid) const {
  auto it = streams_.find(msgid);
  if (it == streams_.end()) return std::nullopt;
  return it->second.interval_s;
}

std::vector<std::uint32_t> TelemetryRates::due(double now_s) {
  std::vector<std::uint32_t> out;
  for (auto& [id, s] : streams_) {
    if (s.interval_s <= 0.0 || now_s < s.next_s) continue;
    out.push_back(id);
    // Keep the phase (no drift) but never fall behind by more than one period after a stall.
    s.next_s = std::max(s.next_s + s.interval_s, now_s);
    if (s.next_s == now_s) s.next_s += s.interval_s;
  }
  return out;
}

}  // namespace vdt::px4sim
