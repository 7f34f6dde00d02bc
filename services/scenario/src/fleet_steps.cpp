// The fleet's script: operator steps go to every twin (each its own OperatorCommand, so each flies the same
// square from its own start), engage steps to one vehicle or every one, fault steps to one vehicle's link.
#include <algorithm>
#include <limits>

#include "fleet_runner.hpp"
#include "text.hpp"

namespace vdt::scenario {
namespace {
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
}  // namespace

void FleetRunner::send_operator_command(bus::Writer<msg::OperatorCommand>& commands, FleetVehicle& v, const Step& st) {
  ++op_sequence_;
  if (!commands.write(operator_command(v.id, op_sequence_, cfg_.operator_id, st, wall_clock_ns())))
    fail(v, "operator command " + std::to_string(op_sequence_) + " not written");
}

// Sleeps `seconds` with a progress line per second, repeating `repeat` (a held stick) to every vehicle if given.
bool FleetRunner::pause(double seconds, const std::string& step, bus::Writer<msg::OperatorCommand>* commands,
                        const Step* repeat) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  auto last_progress = Clock::now();
  auto last_send = Clock::now();
  while (Clock::now() < end) {
    if (!all_alive()) return false;
    if (ctx_.stop().stop_requested()) {
      failures_.push_back("stopped by a signal during step " + step);
      return false;
    }
    if (commands && repeat && Clock::now() - last_send > std::chrono::duration<double>(cfg_.command_resend_s)) {
      for (auto& v : vehicles_) send_operator_command(*commands, *v, *repeat);
      last_send = Clock::now();
    }
    if (Clock::now() - last_progress >= 1s) {
      progress(step, std::chrono::duration<double>(Clock::now() - t0_).count());
      last_progress = Clock::now();
    }
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

std::string FleetRunner::stop_reason(FleetVehicle& v) {
  std::lock_guard lock(v.obs.mutex);
  return v.last_stop_reason.empty() ? std::string() : " (gateway: " + v.last_stop_reason + ")";
}

// A vehicle that no fault was aimed at must have stayed ENGAGED from the first engagement until the landing
// (when the gateway may hand it to AUTO.LAND); one hit by a fault must be engaged again by the end.
void FleetRunner::judge_engagement() {
  const bool lands = cfg_.steps.back().kind == StepKind::Land;
  for (auto& v : vehicles_) {
    std::vector<LinkEvent> events;
    {
      std::lock_guard lock(v->obs.mutex);
      events = v->obs.link_events;
    }
    int breaks = 0;
    bool engaged = false;
    for (const auto& e : events) {
      if (engaged && !e.engaged && (!landing_from_ns_ || e.wall_ns < *landing_from_ns_)) ++breaks;
      engaged = e.engaged;
    }
    if (v->faults.empty() && breaks > 0)
      fail(*v, "left ENGAGED " + std::to_string(breaks) + " time(s) without a fault of its own" + stop_reason(*v));
    if (!lands && engagement(*v) != msg::ENGAGEMENT_ENGAGED)
      fail(*v, "no longer engaged at the end of the script" + stop_reason(*v));
  }
}

void FleetRunner::run_operator_step(bus::Writer<msg::OperatorCommand>& commands, const Step& st) {
  const auto begin = Clock::now();
  if (st.kind == StepKind::Land && !landing_from_ns_) landing_from_ns_ = wall_clock_ns();
  std::vector<bool> follow;  // the aircraft engaged at the start of the step are expected to follow their twins
  for (auto& v : vehicles_) follow.push_back(engagement(*v) == msg::ENGAGEMENT_ENGAGED);
  auto last_send = begin - 1h;
  auto last_progress = begin;
  auto landed = [&](FleetVehicle& v, bool follows) {
    std::lock_guard lock(v.obs.mutex);
    return v.obs.have_twin && v.obs.twin.landed_state() == msg::LANDED_STATE_ON_GROUND &&
           (!follows || (v.obs.have_physical && v.obs.physical.landed_state() == msg::LANDED_STATE_ON_GROUND));
  };
  while (Clock::now() - begin < std::chrono::duration<double>(st.duration_s)) {
    if (!all_alive() || ctx_.stop().stop_requested()) {
      if (ctx_.stop().stop_requested()) failures_.push_back("stopped by a signal during step " + st.name);
      return;
    }
    const bool repeat = st.kind == StepKind::Velocity;
    if (last_send < begin || (repeat && Clock::now() - last_send > std::chrono::duration<double>(cfg_.command_resend_s))) {
      for (auto& v : vehicles_) send_operator_command(commands, *v, st);
      last_send = Clock::now();
    }
    if (Clock::now() - last_progress >= 1s) {
      progress(st.name, std::chrono::duration<double>(Clock::now() - t0_).count());
      last_progress = Clock::now();
    }
    bool done = false;
    if (Clock::now() - begin > 2s) {
      if (st.kind == StepKind::Takeoff) {
        done = std::all_of(vehicles_.begin(), vehicles_.end(), [&](auto& v) {
          std::lock_guard lock(v->obs.mutex);
          return v->obs.have_twin && -(v->obs.twin.position_ned_m().z() - v->start_ned[2]) >= st.altitude_m - 0.2;
        });
      }
      if (st.kind == StepKind::Land) {
        done = true;
        for (size_t i = 0; i < vehicles_.size(); ++i) done = done && landed(*vehicles_[i], follow[i]);
      }
    }
    if (done) break;
    std::this_thread::sleep_for(20ms);
  }
  if (st.kind == StepKind::Land) {
    for (size_t i = 0; i < vehicles_.size(); ++i) {
      FleetVehicle& v = *vehicles_[i];
      std::lock_guard lock(v.obs.mutex);
      if (v.obs.twin.landed_state() != msg::LANDED_STATE_ON_GROUND)
        fail(v, "the twin had not landed after " + number(st.duration_s) + " s");
      else if (follow[i] && v.obs.physical.landed_state() != msg::LANDED_STATE_ON_GROUND)
        fail(v, "the aircraft had not followed the twin to the ground after " + number(st.duration_s) + " s");
    }
  }
}

// Another vehicle's link broke between begin_ns and end_ns: this one must not have noticed. It stays engaged
// with its link up, and its setpoints keep coming at the stream rate (every whole second of the window at
// least 80 % of 30 Hz: a loaded 2-core host shows a few late ones, a vehicle caught in the fault shows none).
nlohmann::json FleetRunner::judge_unaffected(FleetVehicle& v, int64_t begin_ns, int64_t end_ns, const std::string& step) {
  std::vector<LinkEvent> events;
  std::vector<int64_t> stamps;
  {
    std::lock_guard lock(v.obs.mutex);
    events = v.obs.link_events;
    stamps = v.obs.setpoint_stamps;
  }
  std::sort(stamps.begin(), stamps.end());
  int breaks = 0;
  for (const auto& e : events)
    if (e.wall_ns >= begin_ns && e.wall_ns <= end_ns && (!e.link_up || !e.engaged)) ++breaks;
  bool engaged_before = false;
  for (const auto& e : events)
    if (e.wall_ns < begin_ns) engaged_before = e.engaged && e.link_up;
  const auto count = [&](int64_t a, int64_t b) {
    return std::lower_bound(stamps.begin(), stamps.end(), b) - std::lower_bound(stamps.begin(), stamps.end(), a);
  };
  const double window_s = static_cast<double>(end_ns - begin_ns) * 1e-9;
  const auto n = count(begin_ns, end_ns);
  double lowest = std::numeric_limits<double>::infinity();
  for (int64_t t = begin_ns; t + 1'000'000'000 <= end_ns; t += 1'000'000'000)
    lowest = std::min(lowest, static_cast<double>(count(t, t + 1'000'000'000)));
  nlohmann::json j{{"step", step},
                   {"window_s", window_s},
                   {"engaged_before", engaged_before},
                   {"link_or_engagement_breaks", breaks},
                   {"setpoints", n},
                   {"setpoint_rate_hz", window_s > 0 ? static_cast<double>(n) / window_s : 0.0},
                   {"setpoint_rate_min_1s_hz", std::isfinite(lowest) ? lowest : -1.0}};
  if (!engaged_before) {  // every vehicle flies when a fault is injected into one of them
    fail(v, "was not flying (engaged) when " + step + " hit another vehicle" + stop_reason(v));
    return j;
  }
  constexpr double kMinRate = 0.8 * 30.0;
  if (breaks > 0)
    fail(v, "during " + step + " (another vehicle's fault) its link or engagement broke " + std::to_string(breaks) + " time(s)");
  if (std::isfinite(lowest) && lowest < kMinRate)
    fail(v, "during " + step + " (another vehicle's fault) a second had only " + number(lowest) + " setpoints (< " +
                number(kMinRate) + ")");
  return j;
}

void FleetRunner::link_fault(bus::Writer<msg::OperatorCommand>& commands, const Step& st, const Step* flying) {
  FleetVehicle& v = *vehicles_.at(static_cast<size_t>(*st.vehicle - 1));
  if (!v.relay) {
    fail(v, "step " + st.name + ": no relay on its link");
    return;
  }
  const RelayLog before = v.relay->log();
  const int64_t begin = wall_clock_ns();
  std::vector<std::string> found;
  nlohmann::json j;
  if (st.kind == StepKind::LinkOutage) {
    v.relay->cut();
    say(v.id + ": link cut for " + number(st.duration_s) + " s (the others fly on)");
    const bool ok = pause(st.duration_s, st.name, &commands, flying);
    v.relay->restore();
    const int64_t restored = wall_clock_ns();
    say(v.id + ": link restored");
    if (!ok) return;
    pause(bounds_.heartbeat_period_s + bounds_.margin_s + 0.5, st.name, &commands, flying);
    std::vector<LinkEvent> events;
    std::vector<int64_t> stamps;
    {
      std::lock_guard lock(v.obs.mutex);
      events = v.obs.link_events;
      stamps = v.obs.setpoint_stamps;
    }
    j = assess_link_outage(v.relay->log(), begin, restored, events, stamps, bounds_, found);
  } else {
    v.relay->impair({st.loss_ratio, st.burst_length, st.delay_s, st.jitter_s});
    say(v.id + ": link degraded for " + number(st.duration_s) + " s (" + number(st.loss_ratio * 100.0) + " % lost, " +
        number(st.delay_s * 1000.0) + " ms + 0.." + number(st.jitter_s * 1000.0) + " ms)");
    const bool ok = pause(st.duration_s, st.name, &commands, flying);
    const int64_t end = wall_clock_ns();
    v.relay->clear_impairment();
    if (!ok) return;
    std::vector<LinkEvent> events;
    {
      std::lock_guard lock(v.obs.mutex);
      events = v.obs.link_events;
    }
    j = assess_link_degraded(before, v.relay->log(), begin, end, events, bounds_, found);
    j["loss_ratio"] = st.loss_ratio;
    j["delay_s"] = st.delay_s;
  }
  const int64_t end = wall_clock_ns();
  for (const auto& f : found) fail(v, f);
  j["step"] = st.name;
  j["vehicle_id"] = v.id;
  say("fault " + st.name + " on " + v.id + ": " + j.dump());
  v.faults.push_back(j);
  int others_ok = 0;
  for (auto& o : vehicles_) {
    if (o.get() == &v) continue;
    const size_t before_failures = o->failures.size();
    o->unaffected.push_back(judge_unaffected(*o, begin, end, st.name));
    if (o->failures.size() == before_failures) ++others_ok;
  }
  say("fault " + st.name + ": " + std::to_string(others_ok) + " of " + std::to_string(vehicles_.size() - 1) +
      " other vehicle(s) flew on undisturbed");
}

void FleetRunner::fly(bus::Writer<msg::OperatorCommand>& commands) {
  const Step* flying = nullptr;  // the last velocity step: held through a fault like an operator's stick
  for (const auto& st : cfg_.steps) {
    say("step " + st.name + " (" + std::string(name(st.kind)) + (st.vehicle ? " " + fleet_.id_prefix + std::to_string(*st.vehicle) : "") +
        ", up to " + number(st.duration_s) + " s)");
    if (st.vehicle && *st.vehicle > fleet_.count) {
      failures_.push_back("step " + st.name + " aims at vehicle " + std::to_string(*st.vehicle) + " of " +
                          std::to_string(fleet_.count));
      continue;
    }
    switch (st.kind) {
      case StepKind::Engage: {
        std::vector<FleetVehicle*> which;
        for (auto& v : vehicles_)
          if (!st.vehicle || v->index == *st.vehicle) which.push_back(v.get());
        if (engage(which, st.duration_s)) say("engaged again");
        break;
      }
      case StepKind::LinkOutage:
      case StepKind::LinkDegrade: link_fault(commands, st, flying); break;
      default:
        run_operator_step(commands, st);
        flying = st.kind == StepKind::Velocity ? &st : nullptr;
        break;
    }
    if (!all_alive() || ctx_.stop().stop_requested()) return;
  }
}

}  // namespace vdt::scenario
