#include "vdt/px4sim/px4_node.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "vdt/dynamics/quaternion.hpp"
#include "vdt/mavlink/error.hpp"
#include "vdt/mavlink/key_file.hpp"
#include "vdt/mavlink/messages.hpp"

namespace vdt::px4sim {

namespace ml = vdt::mavlink;

namespace {
constexpr double kEarthRadius = 6378137.0;  // WGS-84 equatorial, flat-earth projection about home

ml::ParserConfig strict_endpoint() {
  ml::ParserConfig cfg;
  cfg.deliver_unknown = false;
  return cfg;
}

std::uint32_t boot_ms(double now_s) { return static_cast<std::uint32_t>(std::llround(std::max(0.0, now_s) * 1e3)); }

float f(double v) { return static_cast<float>(v); }

std::uint8_t base_mode(const Commander& c) {
  std::uint8_t m = ml::mode_flag::custom_mode_enabled;
  if (c.armed()) m |= ml::mode_flag::safety_armed;
  // PX4's standard flags for its modes (commander get_mavlink_mode_state).
  switch (c.nav_state()) {
    case NavState::kPosctl: m |= ml::mode_flag::manual_input_enabled | ml::mode_flag::stabilize_enabled; break;
    default: m |= ml::mode_flag::auto_enabled | ml::mode_flag::guided_enabled | ml::mode_flag::stabilize_enabled;
  }
  return m;
}

ml::MavState system_status(const Commander& c) {
  if (c.failsafe()) return ml::MavState::critical;
  return c.armed() ? ml::MavState::active : ml::MavState::standby;
}

}  // namespace

std::uint64_t signing_rejections(const ml::ParserStats& parser, const NodeCounters& node) noexcept {
  return parser.unsigned_rejected + parser.bad_signature + parser.replay + parser.stale_stream +
         parser.stream_table_full + node.unprovisioned_rejected + node.setup_signing_refused;
}

Px4Node::Px4Node(Commander& commander, std::optional<SigningOptions> signing)
    : commander_(commander),
      parser_(strict_endpoint()),
      sender_(commander.params().sysid, commander.params().compid),
      params_(commander),
      missions_(commander),
      signing_(std::move(signing)) {
  sync_signing(true);
}

void Px4Node::set_trusted_link(bool trusted) {
  trusted_ = trusted;
  sync_signing(true);
}

void Px4Node::sync_signing(bool force) {
  if (!signing_) return;
  const SigningKeyStore* store = signing_->store.get();
  if (!force && (store == nullptr || store->generation() == store_generation_)) return;
  const std::optional<ml::SigningKey> key = store != nullptr ? store->key() : signing_->key;
  const std::uint64_t initial = store != nullptr ? store->initial_timestamp() : 0;
  if (store != nullptr) store_generation_ = store->generation();
  if (!key) {
    parser_.set_verifier(std::nullopt);
    sender_.set_signer(std::nullopt);
    return;
  }
  ml::SigningPolicy policy;
  policy.require_signed = signing_->require_signed && !trusted_;
  parser_.set_verifier(ml::SignatureVerifier(*key, policy, signing_->clock));
  // Our timestamps never go back on this link, whatever the new key's initial timestamp says.
  const std::uint64_t last = std::max(initial, sender_.signer() ? sender_.signer()->last_timestamp() : 0);
  sender_.set_signer(ml::Signer(*key, signing_->link_id, signing_->clock, last));
}

bool Px4Node::for_us(std::uint8_t target_system, std::uint8_t target_component) const {
  return addressed_to(commander_.params(), target_system, target_component);
}

void Px4Node::receive(std::span<const std::uint8_t> datagram, double now_s, std::vector<ml::Frame>& out) {
  sync_signing();  // another link may have been given a new key
  parser_.feed_datagram(datagram, [&](const ml::Frame& frame) {
    // Signing required and no key yet: fail closed rather than obey anyone (PX4 would accept everything).
    if (signing_ && signing_->require_signed && !trusted_ && !sender_.signing()) {
      ++counters_.unprovisioned_rejected;
      return;
    }
    dispatch(frame, now_s, out);
  });
}

void Px4Node::status_text(ml::MavSeverity severity, const std::string& text, std::vector<ml::Frame>& out) {
  ml::Statustext t;
  t.severity = severity;
  t.set_text(text);
  out.push_back(sender_.encode(t));
}

void Px4Node::setup_signing(const ml::SetupSigning& s, std::vector<ml::Frame>& out) {
  if (!trusted_ || !signing_ || !signing_->store) {
    ++counters_.setup_signing_refused;  // reported with the other rejections, never one text per frame
    return;
  }
  const ml::SigningKey key(s.secret_key);
  try {
    signing_->store->provision(key, s.initial_timestamp);
  } catch (const ml::MavlinkError&) {
    ++counters_.setup_signing_refused;
    status_text(ml::MavSeverity::critical, "Signing key could not be stored", out);
    return;
  }
  ++counters_.setup_signing_accepted;
  sync_signing();
  status_text(ml::MavSeverity::info, ml::is_zero(key) ? "Signing disabled" : "Signing key set", out);
}

void Px4Node::report_rejections(double now_s, std::vector<ml::Frame>& out) {
  const ml::ParserStats& ps = parser_.stats();
  const std::uint64_t total = signing_rejections(ps, counters_);
  if (total == rejections_reported_ || now_s < next_rejection_report_s_) return;
  rejections_reported_ = total;
  next_rejection_report_s_ = now_s + kRejectionReportPeriodS;
  // Totals since start, within STATUSTEXT's 50 characters for counts below 1000: "Refused: 12 unsigned,
  // 3 forged, 2 replayed, 0 setup" (the vehicle-sim log has the full breakdown).
  status_text(ml::MavSeverity::warning,
              "Refused: " + std::to_string(ps.unsigned_rejected + counters_.unprovisioned_rejected) + " unsigned, " +
                  std::to_string(ps.bad_signature) + " forged, " +
                  std::to_string(ps.replay + ps.stale_stream + ps.stream_table_full) + " replayed, " +
                  std::to_string(counters_.setup_signing_refused) + " setup",
              out);
}

void Px4Node::dispatch(const ml::Frame& fr, double now_s, std::vector<ml::Frame>& out) {
  const Px4Params& p = commander_.params();
  if (fr.sysid() == p.sysid && fr.compid() == p.compid) {
    ++counters_.ignored_own_source;  // our own frames coming back (PX4 ignores them)
    return;
  }
  if (auto ss = ml::decode<ml::SetupSigning>(fr)) {
    if (!for_us(ss->target_system, ss->target_component)) {
      ++counters_.ignored_target;
      return;
    }
    setup_signing(*ss, out);
  } else if (auto c = ml::decode<ml::CommandLong>(fr)) {
    if (!for_us(c->target_system, c->target_component)) {
      ++counters_.ignored_target;
      return;
    }
    command(*c, fr.sysid(), fr.compid(), now_s, out);
  } else if (auto ci = ml::decode<ml::CommandInt>(fr)) {
    if (!for_us(ci->target_system, ci->target_component)) {
      ++counters_.ignored_target;
      return;
    }
    ml::CommandLong cl;  // the same commands; x, y, z are params 5..7
    cl.target_system = ci->target_system;
    cl.target_component = ci->target_component;
    cl.command = ci->command;
    cl.param1 = ci->param1;
    cl.param2 = ci->param2;
    cl.param3 = ci->param3;
    cl.param4 = ci->param4;
    cl.param5 = static_cast<float>(ci->x);
    cl.param6 = static_cast<float>(ci->y);
    cl.param7 = ci->z;
    command(cl, fr.sysid(), fr.compid(), now_s, out);
  } else if (auto sp = ml::decode<ml::SetPositionTargetLocalNed>(fr)) {
    if (!for_us(sp->target_system, sp->target_component)) {
      ++counters_.ignored_target;
      return;
    }
    if (commander_.on_setpoint(*sp, now_s) == SetpointReject::kNone) {
      ++counters_.setpoints_accepted;
    } else {
      ++counters_.setpoints_rejected;
    }
  } else if (auto ts = ml::decode<ml::Timesync>(fr)) {
    if (ts->tc1 != 0 || !for_us(ts->target_system, ts->target_component)) return;
    ml::Timesync reply;
    reply.tc1 = static_cast<std::int64_t>(std::llround(now_s * 1e9));
    reply.ts1 = ts->ts1;
    reply.target_system = fr.sysid();
    reply.target_component = fr.compid();
    out.push_back(sender_.encode(reply));
  } else if (params_.handle(fr, sender_, out) || missions_.handle(fr, now_s, sender_, out)) {
    // the parameter or mission protocol took it
  }
}

void Px4Node::command(const ml::CommandLong& c, std::uint8_t from_sys, std::uint8_t from_comp, double now_s,
                      std::vector<ml::Frame>& out) {
  ++counters_.commands;
  ml::MavResult result = ml::MavResult::unsupported;
  std::vector<ml::Frame> extra;
  switch (c.command) {
    case ml::MavCmd::set_message_interval: {
      const float id = c.param1;
      const bool ok = id >= 0.0F && id == std::floor(id) &&
                      rates_.set_interval(static_cast<std::uint32_t>(id), c.param2);
      result = ok ? ml::MavResult::accepted : ml::MavResult::denied;
      break;
    }
    case ml::MavCmd::request_message: {
      const float id = c.param1;
      const bool ok = id >= 0.0F && id == std::floor(id) && build(static_cast<std::uint32_t>(id), now_s, extra);
      result = ok ? ml::MavResult::accepted : ml::MavResult::denied;
      break;
    }
    case ml::MavCmd::request_autopilot_capabilities:
      build(ml::AutopilotVersion::kId, now_s, extra);
      result = ml::MavResult::accepted;
      break;
    default: result = commander_.handle_command(c, now_s);
  }
  ml::CommandAck ack;
  ack.command = c.command;
  ack.result = result;
  ack.target_system = from_sys;
  ack.target_component = from_comp;
  out.push_back(sender_.encode(ack));
  out.insert(out.end(), extra.begin(), extra.end());  // PX4 sends the requested message after the ack
}

bool Px4Node::build(std::uint32_t msgid, double now_s, std::vector<ml::Frame>& out) {
  const VehicleSnapshot& s = last_;
  const Px4Params& p = commander_.params();
  const Eigen::Vector3d e = dynamics::euler_from_quaternion(s.attitude);
  const double yaw = e.z();
  const double alt_amsl = p.home_alt_m - s.position_ned.z();
  switch (msgid) {
    case ml::Heartbeat::kId: {
      ml::Heartbeat hb;
      hb.type = ml::MavType::vtol_tiltrotor;
      hb.autopilot = ml::MavAutopilot::px4;
      hb.base_mode = base_mode(commander_);
      hb.custom_mode = custom_mode(commander_.nav_state());
      hb.system_status = system_status(commander_);
      out.push_back(sender_.encode(hb));
      return true;
    }
    case ml::SysStatus::kId: {
      ml::SysStatus m;
      constexpr std::uint32_t kSensors = 0x1 | 0x2 | 0x4 | 0x8 | 0x20 | 0x8000;  // gyro acc mag baro gps ...
      m.onboard_control_sensors_present = kSensors;
      m.onboard_control_sensors_enabled = kSensors;
      m.onboard_control_sensors_health = kSensors;
      m.voltage_battery = static_cast<std::uint16_t>(std::clamp(s.battery_voltage_v * 1e3, 0.0, 65534.0));
      m.current_battery = static_cast<std::int16_t>(std::clamp(s.battery_current_a * 100.0, -1.0, 32767.0));
      m.battery_remaining = static_cast<std::int8_t>(std::clamp(std::lround(s.state_of_charge * 100.0), 0L, 100L));
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::SystemTime::kId: {
      ml::SystemTime m;
      m.time_unix_usec = 0;  // no GPS time in the simulation
      m.time_boot_ms = boot_ms(now_s);
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::BatteryStatus::kId: {
      ml::BatteryStatus m;
      m.id = 0;
      m.battery_function = 1;  // MAV_BATTERY_FUNCTION_ALL
      m.type = 3;              // MAV_BATTERY_TYPE_LIPO
      m.temperature = INT16_MAX;
      m.voltages.fill(UINT16_MAX);
      m.voltages[0] = static_cast<std::uint16_t>(std::clamp(s.battery_voltage_v * 1e3, 0.0, 65534.0));
      m.current_battery = static_cast<std::int16_t>(std::clamp(s.battery_current_a * 100.0, -1.0, 32767.0));
      m.current_consumed = -1;
      m.energy_consumed = -1;
      m.battery_remaining = static_cast<std::int8_t>(std::clamp(std::lround(s.state_of_charge * 100.0), 0L, 100L));
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::ExtendedSysState::kId: {
      ml::ExtendedSysState m;
      m.vtol_state = commander_.vtol_state();
      m.landed_state = commander_.landed_state();
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::Attitude::kId: {
      ml::Attitude m;
      m.time_boot_ms = boot_ms(now_s);
      m.roll = f(e.x());
      m.pitch = f(e.y());
      m.yaw = f(yaw);
      m.rollspeed = f(s.body_rate.x());
      m.pitchspeed = f(s.body_rate.y());
      m.yawspeed = f(s.body_rate.z());
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::AttitudeQuaternion::kId: {
      ml::AttitudeQuaternion m;
      m.time_boot_ms = boot_ms(now_s);
      m.q1 = f(s.attitude.w());
      m.q2 = f(s.attitude.x());
      m.q3 = f(s.attitude.y());
      m.q4 = f(s.attitude.z());
      m.rollspeed = f(s.body_rate.x());
      m.pitchspeed = f(s.body_rate.y());
      m.yawspeed = f(s.body_rate.z());
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::LocalPositionNed::kId: {
      ml::LocalPositionNed m;
      m.time_boot_ms = boot_ms(now_s);
      m.x = f(s.position_ned.x());
      m.y = f(s.position_ned.y());
      m.z = f(s.position_ned.z());
      m.vx = f(s.velocity_ned.x());
      m.vy = f(s.velocity_ned.y());
      m.vz = f(s.velocity_ned.z());
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::GlobalPositionInt::kId: {
      ml::GlobalPositionInt m;
      m.time_boot_ms = boot_ms(now_s);
      const double lat = p.home_lat_rad + s.position_ned.x() / kEarthRadius;
      const double lon = p.home_lon_rad + s.position_ned.y() / (kEarthRadius * std::cos(p.home_lat_rad));
      constexpr double kDeg = 180.0 / std::numbers::pi;
      m.lat = static_cast<std::int32_t>(std::llround(lat * kDeg * 1e7));
      m.lon = static_cast<std::int32_t>(std::llround(lon * kDeg * 1e7));
      m.alt = static_cast<std::int32_t>(std::llround(alt_amsl * 1e3));
      m.relative_alt = static_cast<std::int32_t>(std::llround((commander_.home().z() - s.position_ned.z()) * 1e3));
      m.vx = static_cast<std::int16_t>(std::clamp(std::lround(s.velocity_ned.x() * 100.0), -32767L, 32767L));
      m.vy = static_cast<std::int16_t>(std::clamp(std::lround(s.velocity_ned.y() * 100.0), -32767L, 32767L));
      m.vz = static_cast<std::int16_t>(std::clamp(std::lround(s.velocity_ned.z() * 100.0), -32767L, 32767L));
      double hdg = yaw * kDeg;
      if (hdg < 0.0) hdg += 360.0;
      m.hdg = static_cast<std::uint16_t>(std::lround(hdg * 100.0) % 36000);
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::PositionTargetLocalNed::kId: {
      const control::OffboardSetpoint t = commander_.active_target();
      ml::PositionTargetLocalNed m;
      m.time_boot_ms = boot_ms(now_s);
      m.coordinate_frame = ml::MavFrame::local_ned;
      m.type_mask = commander_.active_type_mask();
      m.x = f(t.position_ned.x());
      m.y = f(t.position_ned.y());
      m.z = f(t.position_ned.z());
      m.vx = f(t.velocity_ned.x());
      m.vy = f(t.velocity_ned.y());
      m.vz = f(t.velocity_ned.z());
      m.afx = f(t.acceleration_ned.x());
      m.afy = f(t.acceleration_ned.y());
      m.afz = f(t.acceleration_ned.z());
      m.yaw = f(t.yaw_rad);
      m.yaw_rate = f(t.yaw_rate_rad_s);
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::VfrHud::kId: {
      ml::VfrHud m;
      m.airspeed = f(s.airspeed_mps);
      m.groundspeed = f(s.velocity_ned.head<2>().norm());
      double hdg = yaw * 180.0 / std::numbers::pi;
      if (hdg < 0.0) hdg += 360.0;
      m.heading = static_cast<std::int16_t>(std::lround(hdg) % 360);
      m.throttle = static_cast<std::uint16_t>(std::clamp(std::lround(commander_.autopilot().collective() * 100.0), 0L, 100L));
      m.alt = f(alt_amsl);
      m.climb = f(-s.velocity_ned.z());
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::HomePosition::kId: {
      ml::HomePosition m;
      const Eigen::Vector3d& h = commander_.home();
      constexpr double kDeg = 180.0 / std::numbers::pi;
      m.latitude = static_cast<std::int32_t>(std::llround((p.home_lat_rad + h.x() / kEarthRadius) * kDeg * 1e7));
      m.longitude = static_cast<std::int32_t>(
          std::llround((p.home_lon_rad + h.y() / (kEarthRadius * std::cos(p.home_lat_rad))) * kDeg * 1e7));
      m.altitude = static_cast<std::int32_t>(std::llround((p.home_alt_m - h.z()) * 1e3));
      m.x = f(h.x());
      m.y = f(h.y());
      m.z = f(h.z());
      m.q = {1.0F, 0.0F, 0.0F, 0.0F};
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::AutopilotVersion::kId: {
      ml::AutopilotVersion m;
      m.capabilities = kCapabilities;
      // PX4's version word: major << 24 | minor << 16 | patch << 8 | type (255 = release); v1.14.0 here.
      m.flight_sw_version = (1U << 24U) | (14U << 16U) | (0U << 8U) | 255U;
      m.uid = 0x5644542D4B503200ULL | p.sysid;  // "VDT-KP2" and the system id: stable per vehicle
      out.push_back(sender_.encode(m));
      return true;
    }
    case ml::MissionCurrent::kId: out.push_back(sender_.encode(mission_current_message(commander_))); return true;
    default: return false;
  }
}

void Px4Node::emit(double now_s, const VehicleSnapshot& measured, std::vector<ml::Frame>& out) {
  emit(now_s, measured, commander_.take_announcements(), out);
}

void Px4Node::emit(double now_s, const VehicleSnapshot& measured, const Announcements& news,
                   std::vector<ml::Frame>& out) {
  sync_signing();
  last_ = measured;
  report_rejections(now_s, out);
  for (const StatusMessage& m : news.status) {
    ml::Statustext t;
    t.severity = m.severity;
    t.set_text(m.text);
    out.push_back(sender_.encode(t));
  }
  for (const std::uint16_t seq : news.reached) {
    ml::MissionItemReached r;
    r.seq = seq;
    out.push_back(sender_.encode(r));
    out.push_back(sender_.encode(mission_current_message(commander_)));  // PX4 reports the new current at once
  }
  missions_.tick(now_s, sender_, out);
  for (const std::uint32_t id : rates_.due(now_s)) build(id, now_s, out);
}

}  // namespace vdt::px4sim
