#include "vdt/d2p/bridge.hpp"

#include <cmath>
#include <sstream>

#include "vdt/mavlink/messages.hpp"
#include "vdt/mavlink/px4_commands.hpp"
#include "vdt/mavlink/px4_mode.hpp"

namespace vdt::d2p {
namespace {
namespace mav = vdt::mavlink;
using std::chrono::duration_cast;
using std::chrono::nanoseconds;

constexpr auto kHeartbeatPeriod = std::chrono::seconds(1);
constexpr auto kTimesyncPeriod = std::chrono::seconds(1);

double seconds(nanoseconds d) { return static_cast<double>(d.count()) * 1e-9; }

std::string ms_text(nanoseconds d) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << static_cast<double>(d.count()) * 1e-6 << " ms";
  return s.str();
}

bool in_offboard(const AircraftState& a) {
  return a.has_heartbeat && mav::decode_px4_custom_mode(a.custom_mode) == mav::px4_mode::offboard;
}

void positive(const char* name, nanoseconds d) {
  if (d <= nanoseconds::zero()) throw D2pError(std::string(name) + " = " + std::to_string(d.count()) + " ns: must be > 0");
}
}  // namespace

std::string to_string(SetpointTrigger t) {
  switch (t) {
    case SetpointTrigger::timer:
      return "timer";
    case SetpointTrigger::twin_arrival:
      return "twin_arrival";
  }
  return "setpoint trigger " + std::to_string(static_cast<int>(t));
}

void BridgeConfig::validate() const {
  if (vehicle_id.empty()) throw D2pError("vehicle_id: must not be empty");
  if (own_system == 0 || own_component == 0) throw D2pError("gateway sysid/compid: 0 is a broadcast address");
  if (aircraft_system == 0 || aircraft_component == 0) throw D2pError("aircraft sysid/compid: 0 is a broadcast address");
  if (own_system == aircraft_system && own_component == aircraft_component) {
    throw D2pError("gateway and aircraft share sysid/compid " + std::to_string(own_system) + "/" +
                   std::to_string(own_component) + ": PX4 ignores commands from its own identity");
  }
  // PX4 needs >= 2 Hz as proof of life; far above 100 Hz would flood a radio link.
  if (!std::isfinite(stream_rate_hz) || stream_rate_hz < 2.0 || stream_rate_hz > 200.0) {
    throw D2pError("stream_rate_hz = " + std::to_string(stream_rate_hz) + ": must lie in 2..200");
  }
  if (setpoint_trigger != SetpointTrigger::timer && setpoint_trigger != SetpointTrigger::twin_arrival) {
    throw D2pError("setpoint_trigger = " + to_string(setpoint_trigger) + ": must be timer or twin_arrival");
  }
  // Below one half: a slot's fallback must come before the next slot's window opens (due + period / 2).
  if (!std::isfinite(twin_arrival_grace) || twin_arrival_grace < 0.05 || twin_arrival_grace > 0.45) {
    throw D2pError("twin_arrival_grace = " + std::to_string(twin_arrival_grace) +
                   ": must lie in 0.05..0.45 (a fraction of the stream period)");
  }
  check_type_mask(type_mask);
  limits.validate();
  lead.validate();
  positive("stale_threshold", stale_threshold);
  positive("telemetry_timeout", telemetry_timeout);
  positive("pre_stream", pre_stream);
  positive("confirm_timeout", confirm_timeout);
  positive("engagement_loss_grace", engagement_loss_grace);
  commands.validate();
}

Bridge::Bridge(BridgeConfig config, const Instant& start, std::optional<mavlink::Signer> signer,
               std::optional<mavlink::SignatureVerifier> verifier)
    : config_((config.validate(), std::move(config))),
      shaper_(config_.limits, config_.type_mask),
      lead_(config_.lead),
      commands_(config_.commands, config_.own_system, config_.own_component),
      monitor_(config_.telemetry_timeout),
      telemetry_(config_.aircraft_system, config_.aircraft_component),
      sender_(config_.own_system, config_.own_component, std::move(signer)),
      parser_(mav::ParserConfig{.messages = mav::kCommonMessages, .accept_v1 = true, .deliver_unknown = false,
                                .reject_zero_source = true},
              std::move(verifier)),
      start_(start),
      period_(static_cast<std::int64_t>(std::llround(1e9 / config_.stream_rate_hz))),
      grace_(static_cast<std::int64_t>(std::llround(static_cast<double>(period_.count()) * config_.twin_arrival_grace))),
      slot_due_(start.steady),
      next_heartbeat_(start.steady),
      next_timesync_(start.steady) {
  if (!config_.require_twin_health) {
    twin_healthy_ = true;
    twin_health_detail_.clear();
  }
}

template <class M>
void Bridge::send(const M& msg, BridgeOutput& out) {
  sender_.encode(msg, frame_);
  out.send(frame_);
}

std::uint32_t Bridge::boot_ms(const Instant& now) const {
  return static_cast<std::uint32_t>(duration_cast<std::chrono::milliseconds>(now.steady - start_.steady).count());
}

bool Bridge::streaming_state() const noexcept { return setpoints_flow(state_); }

nanoseconds Bridge::twin_age(const Instant& now) const {
  if (!twin_) return nanoseconds::max();
  // The twin's stamp is another process's wall clock; the arrival time on our steady clock guards against a
  // wall clock that steps. The older of the two readings counts.
  return std::max(nanoseconds(now.wall_ns - twin_->stamp_ns), now.steady - twin_received_);
}

std::optional<std::string> Bridge::twin_problem(const Instant& now) const {
  if (!twin_) return "no twin state received";
  const nanoseconds age = twin_age(now);
  if (age > config_.stale_threshold) {
    return "twin state stale: newest is " + ms_text(age) + " old (threshold " + ms_text(config_.stale_threshold) + ")";
  }
  if (config_.require_twin_health && !twin_healthy_) return "twin unhealthy: " + twin_health_detail_;
  return std::nullopt;
}

std::optional<std::string> Bridge::engage_problem(const Instant& now) const {
  if (auto p = twin_problem(now)) return p;
  if (!monitor_.link_up(now.steady)) return "no telemetry from the aircraft";
  const AircraftState& a = telemetry_.state();
  if (!a.has_heartbeat) return "no HEARTBEAT from the aircraft";
  if (!a.has_position) return "no LOCAL_POSITION_NED from the aircraft";
  return std::nullopt;
}

void Bridge::set_state(EngagementState s, const Instant&, BridgeOutput& out, const std::string& why) {
  if (s == state_) return;
  const EngagementState from = state_;
  const bool was_flown = flown();
  state_ = s;
  if (flown() && !was_flown) lead_.restart();  // the aircraft did not follow what was sent before
  const EventSeverity sev = s == EngagementState::holding ? EventSeverity::warning : EventSeverity::info;
  out.event(sev, "engagement." + to_string(s), to_string(from) + " -> " + to_string(s) + (why.empty() ? "" : ": " + why));
}

bool Bridge::store_twin(const TwinSample& twin, const Instant& now) {
  if (twin_ && twin.stamp_ns < twin_->stamp_ns) {
    // An older stamp is a reordered or repeated sample, dropped. But a sample that carries the next sequence
    // numbers and a stamp older by more than the stale threshold is the twin host's clock stepping back
    // (NTP, an operator, faketime): dropping those would hold every new state until the clock caught up
    // with the last stamp before the step. Such a sample is taken and the step reported; the stale check
    // then judges the new stamps on their own.
    const auto ahead = static_cast<std::uint32_t>(twin.sequence - twin_->sequence);
    const bool next_in_sequence = ahead > 0 && ahead < kClockStepSequenceWindow;
    const bool stepped_back = twin_->stamp_ns - twin.stamp_ns > config_.stale_threshold.count();
    if (!(next_in_sequence && stepped_back)) return false;
    ++twin_clock_steps_;
    lead_.restart();  // its twin history is on the old clock
    pending_clock_step_s_ = static_cast<double>(twin_->stamp_ns - twin.stamp_ns) * 1e-9;
  }
  twin_ = twin;
  twin_received_ = now.steady;
  lead_.observe_twin(twin);
  return true;
}

void Bridge::note_twin_state(const TwinSample& twin, const Instant& now) { (void)store_twin(twin, now); }

void Bridge::on_twin_state(const TwinSample& twin, const Instant& now, BridgeOutput& out) {
  if (!store_twin(twin, now)) return;
  if (config_.setpoint_trigger != SetpointTrigger::twin_arrival || !streaming_state()) return;
  if (now.steady < slot_due_ - period_ / 2) return;  // the next slot's window has not opened yet
  serve_slot(now, out);
}

std::optional<SteadyClock::time_point> Bridge::arrival_window_opens() const noexcept {
  if (config_.setpoint_trigger != SetpointTrigger::twin_arrival || !streaming_state()) return std::nullopt;
  return slot_due_ - period_ / 2;
}

std::chrono::nanoseconds Bridge::tick_phase() const noexcept {
  return config_.setpoint_trigger == SetpointTrigger::twin_arrival ? grace_ : nanoseconds::zero();
}

void Bridge::serve_slot(const Instant& now, BridgeOutput& out) {
  stream_setpoint(now, out);
  slot_due_ += period_;
  // Normally the next window opens after now (grace < period / 2). After a stall it may already have passed:
  // skip such slots rather than sending a burst.
  while (slot_due_ - period_ / 2 <= now.steady) {
    slot_due_ += period_;
    ++slots_skipped_;
  }
}

void Bridge::align_slot(const Instant& now) {
  // The first slot of the grid start + k * period whose fallback (due + grace) is still ahead.
  const nanoseconds since = now.steady - start_.steady;
  const std::int64_t k = since < grace_ ? 0 : (since - grace_) / period_ + 1;
  slot_due_ = start_.steady + k * period_;
}

void Bridge::on_twin_health(bool healthy, const std::string& detail, const Instant& now, BridgeOutput& out) {
  if (!config_.require_twin_health) return;
  twin_healthy_ = healthy;
  twin_health_detail_ = detail;
  if (!healthy && streaming_state()) safety_stop("twin unhealthy: " + detail, now, out);
}

void Bridge::on_request(EngagementRequest request, const Instant& now, BridgeOutput& out) {
  switch (request) {
    case EngagementRequest::engage:
      if (streaming_state()) return;  // already on its way
      if (auto p = engage_problem(now)) {
        out.event(EventSeverity::warning, "engage.rejected", *p);
        return;
      }
      engage(now, out);
      return;
    case EngagementRequest::disengage_hold:
    case EngagementRequest::disengage_land: {
      const bool land = request == EngagementRequest::disengage_land;
      set_state(EngagementState::disengaging, now, out, land ? "operator asked to land" : "operator asked to hold");
      command_mode(land ? mav::px4_mode::auto_land : mav::px4_mode::auto_loiter, now, out);
      return;
    }
  }
}

void Bridge::engage(const Instant& now, BridgeOutput& out) {
  // Start together: the twin is asked to jump to the aircraft, and until it has done so the frame offset
  // keeps the setpoints where the aircraft is (it is re-measured every tick until ENGAGED).
  const AircraftState& a = telemetry_.state();
  offset_ = a.position_ned_m - twin_->position_ned_m;
  out.reanchor(a);
  stream_start_ = now.steady;
  streamed_since_start_ = 0;
  ack_accepted_ = false;
  engagement_lost_since_.reset();
  twin_flew_while_engaged_ = false;
  align_slot(now);
  set_state(EngagementState::streaming, now, out, "streaming setpoints before the Offboard switch");
}

void Bridge::safety_stop(const std::string& reason, const Instant& now, BridgeOutput& out) {
  ++setpoints_withheld_;
  set_state(EngagementState::holding, now, out, reason);
  out.event(EventSeverity::warning, "safety.stop", reason + "; commanding Hold");
  command_mode(mav::px4_mode::auto_loiter, now, out);
}

void Bridge::fail_engagement(const std::string& reason, const Instant& now, BridgeOutput& out) {
  out.event(EventSeverity::error, "engage.failed", reason);
  set_state(EngagementState::disengaged, now, out, reason);
}

void Bridge::command_mode(const mavlink::Px4Mode& mode, const Instant& now, BridgeOutput& out) {
  const bool armed = telemetry_.state().armed;
  commands_.submit(mav::make_px4_set_mode(mode, armed, config_.aircraft_system, config_.aircraft_component));
  flush_commands(now, out);
}

void Bridge::command_arm(const Instant& now, BridgeOutput& out) {
  mav::CommandLong c;
  c.target_system = config_.aircraft_system;
  c.target_component = config_.aircraft_component;
  c.command = mav::MavCmd::component_arm_disarm;
  c.param1 = 1.0F;
  commands_.submit(c);
  flush_commands(now, out);
}

void Bridge::flush_commands(const Instant& now, BridgeOutput& out) {
  if (auto c = commands_.due(now.steady)) send(*c, out);
  if (auto o = commands_.take_outcome()) handle_outcome(*o, now, out);
}

void Bridge::handle_outcome(const CommandOutcome& o, const Instant& now, BridgeOutput& out) {
  const bool accepted = o.result == CommandResult::accepted;
  std::string what = o.command == mav::MavCmd::component_arm_disarm ? "arm" : "mode switch";
  const std::string result = to_string(o.result) + " (MAV_RESULT " + std::to_string(static_cast<int>(o.ack_result)) +
                             ", " + std::to_string(o.attempts) + " attempts)";
  if (o.result == CommandResult::superseded) return;
  switch (state_) {
    case EngagementState::switching_offboard:
    case EngagementState::arming:
      if (accepted) {
        ack_accepted_ = true;
        confirm_deadline_ = now.steady + config_.confirm_timeout;
      } else {
        fail_engagement(what + " " + result, now, out);
      }
      return;
    case EngagementState::holding:
      if (!accepted) out.event(EventSeverity::critical, "safety.hold_failed", "Hold command " + result);
      return;
    case EngagementState::disengaging:
      if (accepted) {
        set_state(EngagementState::disengaged, now, out, "aircraft accepted the mode switch");
      } else {
        out.event(EventSeverity::error, "disengage.failed", what + " " + result);
        set_state(EngagementState::disengaged, now, out, "mode switch " + result);
      }
      return;
    default:
      if (!accepted) out.event(EventSeverity::warning, "command.failed", what + " " + result);
      return;
  }
}

void Bridge::advance(const Instant& now, BridgeOutput& out) {
  const AircraftState& a = telemetry_.state();
  switch (state_) {
    case EngagementState::switching_offboard:
      if (ack_accepted_ && in_offboard(a)) {
        if (a.armed) {
          offset_ = a.position_ned_m - twin_->position_ned_m;
          set_state(EngagementState::engaged, now, out, "aircraft in Offboard and already armed");
        } else {
          ack_accepted_ = false;
          set_state(EngagementState::arming, now, out, "aircraft in Offboard");
          command_arm(now, out);
        }
      } else if (ack_accepted_ && now.steady > confirm_deadline_) {
        fail_engagement("Offboard accepted but the HEARTBEAT never showed it", now, out);
      }
      return;
    case EngagementState::arming:
      if (ack_accepted_ && a.armed && in_offboard(a)) {
        offset_ = a.position_ned_m - twin_->position_ned_m;
        set_state(EngagementState::engaged, now, out, "aircraft armed in Offboard, following the twin");
      } else if (ack_accepted_ && now.steady > confirm_deadline_) {
        fail_engagement("arming accepted but the HEARTBEAT never showed the aircraft armed", now, out);
      }
      return;
    case EngagementState::engaged:
      if (twin_ && !twin_->on_ground) twin_flew_while_engaged_ = true;
      if (config_.land_with_twin && twin_flew_while_engaged_ && twin_ && twin_->on_ground) {
        set_state(EngagementState::disengaging, now, out, "the twin has landed: the aircraft lands in AUTO.LAND");
        command_mode(mav::px4_mode::auto_land, now, out);
        return;
      }
      if (in_offboard(a) && a.armed) {
        engagement_lost_since_.reset();
      } else if (!engagement_lost_since_) {
        engagement_lost_since_ = now.steady;
      } else if (now.steady - *engagement_lost_since_ > config_.engagement_loss_grace) {
        out.event(EventSeverity::warning, "engagement.lost", "the aircraft left Offboard or disarmed");
        set_state(EngagementState::disengaged, now, out, "the aircraft left Offboard or disarmed");
      }
      return;
    default:
      return;
  }
}

bool Bridge::stream_setpoint(const Instant& now, BridgeOutput& out) {
  if (auto p = twin_problem(now)) {
    safety_stop(*p, now, out);
    return false;
  }
  if (!monitor_.link_up(now.steady)) {
    // The aircraft cannot be seen, so neither the lead nor the engagement can be checked. PX4 leaves Offboard on
    // its own after COM_OF_LOSS_T; the Hold asked here wins if the uplink still works. Resuming needs an ENGAGE,
    // because the aircraft will not be where the twin thinks it is.
    safety_stop("aircraft link lost: no telemetry for " + ms_text(config_.telemetry_timeout), now, out);
    return false;
  }
  const AircraftState& a = telemetry_.state();
  const bool pre_engaged = state_ != EngagementState::engaged && state_ != EngagementState::taking_off;
  if (pre_engaged && a.has_position) offset_ = a.position_ned_m - twin_->position_ned_m;
  std::optional<Eigen::Vector3d> aircraft_position;
  if (a.has_position && monitor_.link_up(now.steady)) aircraft_position = a.position_ned_m;
  const ShapeResult r = shaper_.shape(flown() ? lead_.lead(*twin_) : *twin_, offset_, aircraft_position);
  if (r.refusal == ShapeRefusal::non_finite_twin || r.refusal == ShapeRefusal::non_finite_offset) {
    safety_stop("twin state not finite", now, out);
    return false;
  }
  if (!r.setpoint) {
    ++setpoints_withheld_;  // the aircraft's position is unknown: a position lead cannot be bounded
    return false;
  }
  last_twin_age_s_ = seconds(twin_age(now));
  send(to_mavlink(*r.setpoint, boot_ms(now), config_.aircraft_system, config_.aircraft_component), out);
  monitor_.setpoint_sent(now.steady);
  if (flown()) lead_.observe_setpoint(now.wall_ns, r.setpoint->velocity_ned_mps.cast<double>());
  ++setpoints_sent_;
  ++streamed_since_start_;
  out.setpoint_sent(*r.setpoint, setpoint_sequence_++, now);
  return true;
}

void Bridge::periodic(const Instant& now, BridgeOutput& out) {
  if (now.steady >= next_heartbeat_) {
    mav::Heartbeat hb;
    hb.type = mav::MavType::gcs;
    hb.autopilot = mav::MavAutopilot::invalid;
    hb.system_status = mav::MavState::active;
    send(hb, out);
    next_heartbeat_ = std::max(next_heartbeat_ + kHeartbeatPeriod, now.steady);
  }
  if (now.steady >= next_timesync_) {
    mav::Timesync ts;
    ts.tc1 = 0;
    ts.ts1 = monitor_.timesync_request(now.steady);
    ts.target_system = config_.aircraft_system;
    ts.target_component = config_.aircraft_component;
    send(ts, out);
    next_timesync_ = std::max(next_timesync_ + kTimesyncPeriod, now.steady);
  }
}

void Bridge::watch_link(const Instant& now, BridgeOutput& out) {
  const bool up = monitor_.link_up(now.steady);
  if (up == link_was_up_) return;
  link_was_up_ = up;
  if (up) {
    if (link_ever_up_) out.event(EventSeverity::info, "link.restored", "telemetry from the aircraft again");
    link_ever_up_ = true;
  } else {
    out.event(EventSeverity::warning, "link.lost", "no telemetry from the aircraft for " + ms_text(config_.telemetry_timeout));
  }
}

bool Bridge::flown() const noexcept {
  return state_ == EngagementState::taking_off || state_ == EngagementState::engaged;
}

void Bridge::update_lead(const Instant& now, BridgeOutput& out) {
  if (!flown()) return;
  if (!lead_.update(now.wall_ns, monitor_.round_trip_time_s().value_or(-1.0))) return;
  // Announced when it has moved noticeably, not at every renewal.
  if (std::abs(lead_.lead_s() - announced_lead_s_) < 0.02) return;
  announced_lead_s_ = lead_.lead_s();
  out.event(EventSeverity::info, "d2p.lead",
            "setpoint lead " + ms_text(std::chrono::nanoseconds(std::llround(lead_.lead_s() * 1e9))) +
                " (aircraft response lag " +
                ms_text(std::chrono::nanoseconds(std::llround(lead_.response_lag_s().value_or(0.0) * 1e9))) + ")");
}

void Bridge::tick(const Instant& now, BridgeOutput& out) {
  if (pending_clock_step_s_) {
    out.event(EventSeverity::warning, "twin.clock_step",
              "the twin's stamps stepped back by " + std::to_string(*pending_clock_step_s_) +
                  " s with its sequence going on: taken as the twin host's clock stepping back");
    pending_clock_step_s_.reset();
  }
  periodic(now, out);
  watch_link(now, out);
  if (state_ == EngagementState::disengaged && config_.auto_engage && !auto_engaged_ && !engage_problem(now)) {
    auto_engaged_ = true;
    engage(now, out);
  }
  if (streaming_state()) {
    if (config_.setpoint_trigger == SetpointTrigger::timer) {
      stream_setpoint(now, out);
    } else if (now.steady >= slot_due_ + grace_) {
      // No twin sample served this slot: the timer fallback keeps the stream alive from the newest state.
      const std::uint64_t before = setpoints_sent_;
      serve_slot(now, out);
      setpoints_by_fallback_ += setpoints_sent_ - before;
    }
  }
  if (state_ == EngagementState::streaming) {
    const auto needed = static_cast<std::uint64_t>(std::ceil(config_.stream_rate_hz * seconds(config_.pre_stream) - 1e-9));
    if (now.steady - stream_start_ >= config_.pre_stream && streamed_since_start_ >= needed) {
      ack_accepted_ = false;
      set_state(EngagementState::switching_offboard, now, out, "setpoints streamed for " + ms_text(now.steady - stream_start_));
      command_mode(mav::px4_mode::offboard, now, out);
    }
  }
  flush_commands(now, out);
  advance(now, out);
  update_lead(now, out);
  const AircraftState& a = telemetry_.state();
  if (twin_ && a.has_position) {
    monitor_.sync(twin_->position_ned_m + offset_, twin_->velocity_ned_mps, a.position_ned_m, a.velocity_ned_mps);
  }
}

void Bridge::handle_frame(const mavlink::Frame& frame, const Instant& now, BridgeOutput& out) {
  if (frame.sysid() != config_.aircraft_system) return;
  if (frame.compid() == config_.aircraft_component) {
    monitor_.telemetry_frame(frame.sysid(), frame.compid(), frame.seq(), now.steady);
  }
  if (auto ack = mav::decode<mav::CommandAck>(frame)) {
    commands_.on_ack(*ack, now.steady);
    if (auto o = commands_.take_outcome()) handle_outcome(*o, now, out);
  } else if (auto ts = mav::decode<mav::Timesync>(frame)) {
    if (ts->tc1 != 0) {
      monitor_.timesync_answer(ts->ts1, now.steady);
    } else {
      // PX4 measures the link too; answering keeps its timesync estimate (and its log) meaningful.
      mav::Timesync answer;
      answer.tc1 = now.wall_ns;
      answer.ts1 = ts->ts1;
      answer.target_system = frame.sysid();
      answer.target_component = frame.compid();
      send(answer, out);
    }
  } else if (telemetry_.apply(frame, now.wall_ns)) {
    const AircraftState& a = telemetry_.state();
    if (flown() && a.has_position && frame.msgid() == mav::LocalPositionNed::kId) {
      lead_.observe_aircraft(now.wall_ns, a.velocity_ned_mps);
    }
    out.aircraft_state(a);
  }
  advance(now, out);
}

void Bridge::on_datagram(std::span<const std::uint8_t> datagram, const Instant& now, BridgeOutput& out) {
  parser_.feed_datagram(datagram, [&](const mavlink::Frame& f) { handle_frame(f, now, out); });
}

LinkReport Bridge::report(const Instant& now) {
  LinkReport r;
  const AircraftState& a = telemetry_.state();
  r.link_up = monitor_.link_up(now.steady);
  r.engagement = state_;
  r.aircraft_custom_mode = a.custom_mode;
  r.aircraft_armed = a.armed;
  r.setpoint_rate_hz = monitor_.setpoint_rate_hz(now.steady);
  r.setpoints_sent = setpoints_sent_;
  r.setpoints_withheld = setpoints_withheld_;
  r.telemetry_loss_ratio = monitor_.telemetry_loss_ratio();
  r.round_trip_time_s = monitor_.round_trip_time_s().value_or(-1.0);
  r.twin_state_age_s = last_twin_age_s_;
  r.lead_s = lead_.lead_s();
  r.response_lag_s = lead_.response_lag_s().value_or(-1.0);
  r.twin_clock_steps = twin_clock_steps_;
  r.setpoints_by_fallback = setpoints_by_fallback_;
  r.slots_skipped = slots_skipped_;
  r.sync_position_error_m = monitor_.sync_position_error_m();
  r.sync_velocity_error_mps = monitor_.sync_velocity_error_mps();
  r.mavlink_errors = parser_.stats().errors();
  r.commands_sent = commands_.sent();
  return r;
}

}  // namespace vdt::d2p
