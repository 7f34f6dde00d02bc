// The script: operator steps go to the twin as OperatorCommands (velocity repeated like a held stick),
// engagement steps go to the gateway, fault steps break a part and check what the loop did about it.
#include "runner.hpp"
#include "text.hpp"

namespace vdt::scenario {
namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

bool is_operator_step(StepKind k) {
  return k == StepKind::Takeoff || k == StepKind::Velocity || k == StepKind::Hold || k == StepKind::Land;
}
}  // namespace

msg::OperatorCommand operator_command(const std::string& vehicle_id, uint32_t sequence, const std::string& operator_id,
                                      const Step& st, int64_t stamp_ns) {
  msg::OperatorCommand c;
  c.vehicle_id(vehicle_id);
  c.sequence_number(sequence);
  c.stamp_ns(stamp_ns);
  c.operator_id(operator_id);
  c.yaw_mode(msg::YAW_MODE_HOLD);
  switch (st.kind) {
    case StepKind::Takeoff:
      c.kind(msg::COMMAND_KIND_TAKEOFF);
      c.takeoff_altitude_m(st.altitude_m);
      break;
    case StepKind::Velocity:
      c.kind(msg::COMMAND_KIND_VELOCITY);
      c.velocity_ned_mps().x(st.velocity_ned_mps[0]);
      c.velocity_ned_mps().y(st.velocity_ned_mps[1]);
      c.velocity_ned_mps().z(st.velocity_ned_mps[2]);
      break;
    case StepKind::Land: c.kind(msg::COMMAND_KIND_LAND); break;
    default: c.kind(msg::COMMAND_KIND_HOLD); break;
  }
  return c;
}

std::string not_running_in(const std::map<std::string, std::pair<int32_t, msg::ServiceState>>& health,
                           const std::vector<std::pair<std::string, pid_t>>& services, bool degraded_ok) {
  std::string missing;
  for (const auto& [name, pid] : services) {
    auto it = health.find(name);
    std::string state;
    if (it == health.end() || it->second.first != pid)
      state = "never heard on the bus";
    else if (it->second.second != msg::SERVICE_STATE_RUNNING &&
             !(degraded_ok && it->second.second == msg::SERVICE_STATE_DEGRADED))
      state = std::string(msg::reflect::enum_name(it->second.second));
    else
      continue;
    missing += (missing.empty() ? "" : ", ") + name + " (pid " + std::to_string(pid) + ") " + state;
  }
  return missing;
}

void Runner::send_operator_command(bus::Writer<msg::OperatorCommand>& commands, const Step& st) {
  ++op_sequence_;
  if (!commands.write(operator_command(cfg_.vehicle_id, op_sequence_, cfg_.operator_id, st, wall_clock_ns())))
    failures_.push_back("operator command " + std::to_string(op_sequence_) + " not written");
}

// Sleeps `seconds` with a progress line per second; false if a part died or a signal came.
bool Runner::pause(double seconds, const std::string& step) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  auto last_progress = Clock::now();
  while (Clock::now() < end) {
    if (!all_alive()) return false;
    if (ctx_.stop().stop_requested()) {
      failures_.push_back("stopped by a signal during step " + step);
      return false;
    }
    if (Clock::now() - last_progress >= 1s) {
      progress(step, std::chrono::duration<double>(Clock::now() - t0_).count());
      last_progress = Clock::now();
    }
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

void Runner::run_operator_step(bus::Writer<msg::OperatorCommand>& commands, const Step& st) {
  const auto begin = Clock::now();
  const bool follow = engagement() == msg::ENGAGEMENT_ENGAGED;  // the aircraft is expected to follow the twin
  auto last_send = begin - 1h;
  auto last_progress = begin;
  while (Clock::now() - begin < std::chrono::duration<double>(st.duration_s)) {
    if (!all_alive() || ctx_.stop().stop_requested()) {
      if (ctx_.stop().stop_requested()) failures_.push_back("stopped by a signal during step " + st.name);
      return;
    }
    const bool repeat = st.kind == StepKind::Velocity;
    if (last_send < begin || (repeat && Clock::now() - last_send > std::chrono::duration<double>(cfg_.command_resend_s))) {
      send_operator_command(commands, st);
      last_send = Clock::now();
    }
    if (Clock::now() - last_progress >= 1s) {
      progress(st.name, std::chrono::duration<double>(Clock::now() - t0_).count());
      last_progress = Clock::now();
    }
    bool done = false;
    {
      std::lock_guard lock(obs_.mutex);
      if (st.kind == StepKind::Takeoff)
        done = obs_.have_twin && -obs_.twin.position_ned_m().z() >= st.altitude_m - 0.2 && Clock::now() - begin > 2s;
      // An engaged aircraft follows the twin down (the gateway hands it to AUTO.LAND at the twin's
      // touchdown): the step is over when both are on the ground.
      if (st.kind == StepKind::Land)
        done = obs_.have_twin && obs_.twin.landed_state() == msg::LANDED_STATE_ON_GROUND && Clock::now() - begin > 2s &&
               (!follow || (obs_.have_physical && obs_.physical.landed_state() == msg::LANDED_STATE_ON_GROUND));
    }
    if (done) break;
    std::this_thread::sleep_for(20ms);
  }
  if (st.kind == StepKind::Land) {
    std::lock_guard lock(obs_.mutex);
    if (obs_.twin.landed_state() != msg::LANDED_STATE_ON_GROUND)
      failures_.push_back("the twin had not landed after " + number(st.duration_s) + " s");
    else if (follow && obs_.physical.landed_state() != msg::LANDED_STATE_ON_GROUND)
      failures_.push_back("the aircraft had not followed the twin to the ground after " + number(st.duration_s) + " s");
  }
}

// SIGKILL to a part, as a crash would; the time of the kill, or nullopt (a failure) if it was not running.
std::optional<int64_t> Runner::kill_part(const std::string& name, const Step& st) {
  Child* part = child(name);
  if (!part || !part->running()) {
    failures_.push_back("step " + st.name + ": " + name + " is not running");
    return std::nullopt;
  }
  const int64_t killed = wall_clock_ns();
  part->kill_as_fault();
  say("killed " + name + " (pid " + std::to_string(part->pid()) + ") with SIGKILL; " +
      (st.restart ? "restarting it after " : "watching for ") + number(st.duration_s) + " s");
  return killed;
}

void Runner::kill_twin(const Step& st) {
  const auto killed = kill_part("flight-dynamics", st);
  if (!killed || !pause(st.duration_s, st.name)) return;
  int64_t last_twin;
  {
    std::lock_guard lock(obs_.mutex);
    last_twin = obs_.twin.stamp_ns();  // nothing newer can come: the twin is dead
  }
  auto j = assess_twin_kill(relay_->log(), *killed, last_twin, bounds_, failures_);
  j["step"] = st.name;
  say("fault " + st.name + ": " + j.dump());
  faults_.push_back(j);
}

// SIGKILL to the gateway, as a crash or a power cut of the machine next to the radio would: nobody tells the
// aircraft anything, so it must fall back on its own. With `restart`, a new gateway is started after
// duration_s; it has to find the aircraft and then wait, disengaged, for the operator's ENGAGE.
void Runner::kill_gateway(const Step& st) {
  const auto killed = kill_part("d2p-gateway", st);
  if (!killed) return;
  {
    // Its last LinkStatus is all there will be: the engaged window ends here, and the next gateway starts afresh.
    std::lock_guard lock(obs_.mutex);
    if (obs_.engaged_since_ns) metrics_.add_window(*obs_.engaged_since_ns, *killed);
    obs_.engaged_since_ns.reset();
    obs_.have_link = false;
  }
  if (!pause(st.duration_s, st.name)) return;
  std::optional<GatewayRestart> restart;
  if (st.restart && !(restart = restart_gateway(st.name))) return;
  auto j = assess_gateway_kill(relay_->log(), *killed, wall_clock_ns(), restart, bounds_, failures_);
  j["step"] = st.name;
  say("fault " + st.name + ": " + j.dump());
  faults_.push_back(j);
}

// A new d2p-gateway with the run's config: RUNNING, the aircraft heard, and then a while to show that it
// leaves the aircraft alone until an ENGAGE.
std::optional<GatewayRestart> Runner::restart_gateway(const std::string& step) {
  GatewayRestart r;
  r.started_ns = wall_clock_ns();
  auto& gw = start("d2p-gateway", {"--config", gateway_config_.string()});
  const std::vector<std::pair<std::string, pid_t>> service{{"d2p-gateway", gw.pid()}};
  const bool up = wait_until(
      [&] {
        const bool running = not_running(service).empty();
        if (running && !r.running_ns) r.running_ns = wall_clock_ns();
        std::lock_guard lock(obs_.mutex);
        // The killed gateway's last LinkStatus said link up too: only one stamped after the restart counts.
        const bool heard = obs_.have_link && obs_.link.stamp_ns() > r.started_ns && obs_.link.link_up();
        if (running && heard && !r.link_up_ns) r.link_up_ns = wall_clock_ns();
        return r.link_up_ns.has_value();
      },
      cfg_.health_timeout_s, "the restarted d2p-gateway to report RUNNING and hear the aircraft (step " + step + ")",
      [&] { return not_running(service); });
  if (!up) return std::nullopt;
  say("d2p-gateway restarted (pid " + std::to_string(gw.pid()) + "); it must wait for ENGAGE");
  if (!pause(bounds_.heartbeat_period_s + bounds_.margin_s + 1.0, step)) return std::nullopt;
  return r;
}

void Runner::cut_link(const Step& st) {
  const int64_t cut = wall_clock_ns();
  relay_->cut();
  say("link cut for " + number(st.duration_s) + " s");
  const bool ok = pause(st.duration_s, st.name);
  relay_->restore();
  const int64_t restored = wall_clock_ns();
  say("link restored");
  if (!ok) return;
  // Time for the gateway to hear the aircraft again and say so.
  pause(bounds_.heartbeat_period_s + bounds_.margin_s + 0.5, st.name);
  std::vector<LinkEvent> events;
  std::vector<int64_t> stamps;
  {
    std::lock_guard lock(obs_.mutex);
    events = obs_.link_events;
    stamps = obs_.setpoint_stamps;
  }
  auto j = assess_link_outage(relay_->log(), cut, restored, events, stamps, bounds_, failures_);
  j["step"] = st.name;
  say("fault " + st.name + ": " + j.dump());
  faults_.push_back(j);
}

void Runner::degrade_link(const Step& st) {
  const RelayLog before = relay_->log();
  const int64_t begin = wall_clock_ns();
  relay_->impair({st.loss_ratio, st.burst_length, st.delay_s, st.jitter_s});
  say("link degraded for " + number(st.duration_s) + " s: " + number(st.loss_ratio * 100.0) +
      " % lost" +
      (st.burst_length ? " in bursts of " + number(*st.burst_length) + " on average"
                       : std::string()) +
      ", " + number(st.delay_s * 1000.0) + " ms + 0.." + number(st.jitter_s * 1000.0) +
      " ms added, each way");
  const bool ok = pause(st.duration_s, st.name);
  msg::LinkStatus at_end;
  {
    std::lock_guard lock(obs_.mutex);
    at_end = obs_.link;
  }
  const int64_t end = wall_clock_ns();
  relay_->clear_impairment();
  say("link clear again");
  if (!ok) return;
  std::vector<LinkEvent> events;
  {
    std::lock_guard lock(obs_.mutex);
    events = obs_.link_events;
  }
  auto j = assess_link_degraded(before, relay_->log(), begin, end, events, bounds_, failures_);
  j["step"] = st.name;
  j["loss_ratio"] = st.loss_ratio;
  j["burst_length"] = st.burst_length.value_or(LossProcess::independent_burst_length(st.loss_ratio));
  j["delay_s"] = st.delay_s;
  j["jitter_s"] = st.jitter_s;
  j["gateway_round_trip_time_s"] = at_end.round_trip_time_s();
  j["gateway_telemetry_loss_ratio_since_start"] = at_end.telemetry_loss_ratio();
  say("fault " + st.name + ": " + j.dump());
  faults_.push_back(j);
}

// The aircraft lands on its own (AUTO.LAND through the gateway), whatever the twin does: the way down after a
// fault, or an operator ending a flight from the gateway.
void Runner::land_aircraft(const Step& st) {
  request(msg::ENGAGEMENT_ACTION_DISENGAGE_LAND);
  const auto begin = Clock::now();
  wait_until(
      [&] {
        if (Clock::now() - last_progress_ >= 1s) {
          progress(st.name, std::chrono::duration<double>(Clock::now() - t0_).count());
          last_progress_ = Clock::now();
        }
        std::lock_guard lock(obs_.mutex);
        return Clock::now() - begin > 2s && obs_.have_physical &&
               obs_.physical.landed_state() == msg::LANDED_STATE_ON_GROUND;
      },
      st.duration_s, "the aircraft to land (step " + st.name + ")");
}

void Runner::fly(bus::Writer<msg::OperatorCommand>& commands) {
  bool faulted = false;
  for (const auto& st : cfg_.steps) {
    say("step " + st.name + " (" + std::string(name(st.kind)) + ", up to " + number(st.duration_s) + " s)");
    const size_t failures_before = failures_.size();
    switch (st.kind) {
      case StepKind::Engage:
        if (engage_aircraft(st.duration_s)) say("engaged again");
        break;
      case StepKind::AircraftLand: land_aircraft(st); break;
      case StepKind::KillGateway:
        faulted = true;
        kill_gateway(st);
        break;
      case StepKind::KillTwin:
        faulted = true;
        kill_twin(st);
        break;
      case StepKind::LinkOutage:
        faulted = true;
        cut_link(st);
        break;
      case StepKind::FreezeTwin:
        faulted = true;
        freeze_twin(st);
        break;
      case StepKind::LinkDegrade: degrade_link(st); break;
      case StepKind::BusLoss: lose_on_bus(st); break;
      default: run_operator_step(commands, st); break;
    }
    if (!all_alive() || ctx_.stop().stop_requested()) return;
    if (failures_.size() > failures_before && st.kind == StepKind::Engage) return;  // the rest needs the aircraft
  }
  const StepKind last = cfg_.steps.back().kind;
  if (!faulted && is_operator_step(last) && last != StepKind::Land && engagement() != msg::ENGAGEMENT_ENGAGED)
    failures_.push_back("the aircraft was no longer engaged at the end of the script");
}

}  // namespace vdt::scenario
