#include "vdt/twin/fleet_scheduler.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "vdt/app/inbox.hpp"
#include "vdt/app/pacer.hpp"
#include "vdt/app/realtime.hpp"

namespace vdt::twin {
namespace {

std::int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The names, comma separated, cut to about `limit` characters with a count of the rest: a health detail is a
// bounded string on the bus (ServiceHealth.detail has 256 characters), and a fleet has hundreds of names.
std::string join(const std::vector<std::string>& names, std::size_t limit) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string next = (out.empty() ? "" : ", ") + names[i];
    if (out.size() + next.size() > limit) return out + " and " + std::to_string(names.size() - i) + " more";
    out += next;
  }
  return out;
}

}  // namespace

unsigned resolve_workers(unsigned requested, std::size_t vehicles) {
  unsigned n = requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  n = std::min<std::size_t>(n, std::max<std::size_t>(vehicles, 1));
  return std::max(n, 1u);
}

std::vector<std::vector<TwinConfig>> partition_vehicles(const std::vector<TwinConfig>& vehicles, unsigned workers) {
  if (workers == 0) throw std::invalid_argument("partition_vehicles: at least one worker");
  std::vector<std::vector<TwinConfig>> groups(workers);
  for (std::size_t i = 0; i < vehicles.size(); ++i) groups[i % workers].push_back(vehicles[i]);
  return groups;
}

// Hands the group's output on to the owner's. A step's states are held until the instant they are stamped with
// (flush), so that they leave on the grid instant and not when the last twin of the worker has been computed;
// events pass at once.
class FleetScheduler::WorkerOutput : public FleetOutput {
 public:
  explicit WorkerOutput(FleetOutput& out) : out_(out) {}
  void state(const msg::VehicleState& s) override { pending_.push_back(s); }
  // Hands out the held states; true if there were any.
  bool flush() {
    if (pending_.empty()) return false;
    for (const auto& s : pending_) out_.state(s);
    pending_.clear();
    return true;
  }
  void event(msg::Severity severity, const std::string& code, const std::string& text, const std::string& vehicle_id,
             std::uint32_t related_sequence) override {
    out_.event(severity, code, text, vehicle_id, related_sequence);
  }
 private:
  FleetOutput& out_;
  std::vector<msg::VehicleState> pending_;  // reused: no allocation per round once it has grown
};

struct FleetScheduler::Worker {
  Worker(std::size_t i, FleetConfig config, FleetOutput& out) : index(i), output(out) {
    for (const auto& v : config.vehicles) vehicles.push_back(v.id);
    fleet = std::make_unique<Fleet>(std::move(config), output);
    stats.vehicles = vehicles;
  }
  std::size_t index;
  std::vector<std::string> vehicles;
  WorkerOutput output;
  std::unique_ptr<Fleet> fleet;  // touched only by the worker thread once it runs

  app::Inbox<std::function<void(Fleet&)>> inbox;  // commands and databases for this worker's vehicles

  mutable std::mutex stats_mutex;
  WorkerStats stats;
  std::deque<std::chrono::steady_clock::time_point> recent_stalls;  // worker thread only

  std::atomic<bool> started{false}, finished{false};
  std::jthread thread;
};

FleetScheduler::FleetScheduler(SchedulerConfig config, FleetOutput& output, FleetHealth& health)
    : config_(std::move(config)), output_(output), health_(health) {
  if (config_.fleet.vehicles.empty()) throw std::invalid_argument("FleetScheduler: no vehicles");
  const unsigned n = resolve_workers(config_.workers, config_.fleet.vehicles.size());
  auto groups = partition_vehicles(config_.fleet.vehicles, n);
  for (std::size_t i = 0; i < groups.size(); ++i) {
    FleetConfig fc = config_.fleet;
    fc.vehicles = std::move(groups[i]);
    for (const auto& v : fc.vehicles) worker_of_[v.id] = i;
    workers_.push_back(std::make_unique<Worker>(i, std::move(fc), output_));
  }
}

FleetScheduler::~FleetScheduler() { stop(); }

void FleetScheduler::start() {
  std::lock_guard lock(mutex_);
  if (running_) return;
  running_ = true;
  for (auto& w : workers_) {
    Worker& worker = *w;
    worker.thread = std::jthread([this, &worker](std::stop_token stop) { run(worker, stop); });
  }
}

void FleetScheduler::stop() {
  for (auto& w : workers_) {
    if (!w->thread.joinable()) continue;
    w->thread.request_stop();  // also wakes a worker waiting on its inbox
    w->thread.join();
  }
}

void FleetScheduler::post_to(Worker& w, std::function<void(Fleet&)> f) {
  w.inbox.post(std::move(f));
}

void FleetScheduler::post_to_all(const std::function<void(Fleet&)>& f) {
  for (auto& w : workers_) post_to(*w, f);
}

void FleetScheduler::post(const std::string& vehicle_id, std::function<void(Fleet&)> f) {
  const auto it = worker_of_.find(vehicle_id);
  post_to(*workers_[it == worker_of_.end() ? 0 : it->second], std::move(f));
}

void FleetScheduler::offer(const VerifiedAeroDb& db) {
  {
    std::lock_guard lock(mutex_);
    offered_.insert(db.db->info().id);
  }
  post_to_all([db](Fleet& f) { f.offer(db); });
}

void FleetScheduler::set_active(const std::string& db_id) {
  {
    std::lock_guard lock(mutex_);
    active_id_ = db_id;
  }
  post_to_all([db_id](Fleet& f) { f.set_active(db_id); });
}

void FleetScheduler::withdraw(const std::string& db_id) {
  {
    std::lock_guard lock(mutex_);
    offered_.erase(db_id);
  }
  post_to_all([db_id](Fleet& f) { f.withdraw(db_id); });
}

void FleetScheduler::select(const msg::AeroDbSelection& s) {
  const std::string vehicle = s.vehicle_id().c_str();
  if (vehicle != "*") return post(vehicle, [s](Fleet& f) { f.select(s); });
  bool known;
  {
    std::lock_guard lock(mutex_);
    known = offered_.count(s.db_id().c_str()) > 0;
  }
  // A selection for every twin that cannot succeed is refused once (by the first worker), not once per worker.
  if (!known || !started()) return post_to(*workers_.front(), [s](Fleet& f) { f.select(s); });
  post_to_all([s](Fleet& f) { f.select(s); });
}

void FleetScheduler::command(const msg::OperatorCommand& c) {
  post(c.vehicle_id().c_str(), [c](Fleet& f) { f.command(c); });
}

void FleetScheduler::reanchor(const msg::VehicleState& a) {
  // An aircraft without a twin here is not ours: dropped, as Fleet::reanchor does.
  if (worker_of(a.vehicle_id().c_str()) < 0) return;
  post(a.vehicle_id().c_str(), [a](Fleet& f) { f.reanchor(a); });
}

bool FleetScheduler::started() const {
  return std::all_of(workers_.begin(), workers_.end(), [](const auto& w) { return w->started.load(); });
}

bool FleetScheduler::finished() const {
  return std::all_of(workers_.begin(), workers_.end(), [](const auto& w) { return w->finished.load(); });
}

std::string FleetScheduler::waiting_for() const {
  if (started()) return "";
  if (!config_.fleet.aerodb_id.empty()) return config_.fleet.aerodb_id;
  std::lock_guard lock(mutex_);
  return active_id_.empty() ? "the active database from aerodb-service" : active_id_;
}

int FleetScheduler::worker_of(const std::string& vehicle_id) const {
  const auto it = worker_of_.find(vehicle_id);
  return it == worker_of_.end() ? -1 : static_cast<int>(it->second);
}

std::vector<WorkerStats> FleetScheduler::stats() const {
  std::vector<WorkerStats> out;
  for (const auto& w : workers_) {
    std::lock_guard lock(w->stats_mutex);
    out.push_back(w->stats);
  }
  return out;
}

void FleetScheduler::run(Worker& w, std::stop_token stop) {
  auto drain = [&w] {
    for (auto& f : w.inbox.take_all()) f(*w.fleet);
  };
  // Before the database is known there is nothing to fly: wait for inputs without spinning.
  while (!stop.stop_requested()) {
    drain();
    if (w.fleet->started()) break;
    w.inbox.wait_for(std::chrono::milliseconds(20), stop);
  }
  if (stop.stop_requested()) return;
  {
    const std::string scheduling = app::enter_realtime(config_.lockstep ? 0 : config_.realtime_priority);
    std::lock_guard lock(w.stats_mutex);
    w.stats.scheduling = scheduling;
  }
  w.started = true;

  const double control_hz = config_.fleet.control_rate_hz, state_hz = config_.fleet.state_rate_hz;
  const auto dt_ns = static_cast<std::int64_t>(std::llround(1e9 / control_hz));
  const auto state_period_ns = static_cast<std::int64_t>(std::llround(1e9 / state_hz));
  const std::int64_t steps_per_state = std::max<std::int64_t>(1, std::llround(control_hz / state_hz));
  const std::int64_t stall_ns =
      std::max<std::int64_t>(10 * dt_ns, std::chrono::nanoseconds(config_.stall_threshold).count());
  // Every worker starts on the next instant of the wall clock's state grid, so all stamps share one grid.
  const std::int64_t real_now = clock_ns(CLOCK_REALTIME), mono_now = clock_ns(CLOCK_MONOTONIC);
  std::int64_t epoch_real = (real_now / state_period_ns + 1) * state_period_ns;
  const std::int64_t epoch_mono = mono_now + (epoch_real - real_now);
  // Steps taken since the epoch, skipped ones included: step k+1 takes the twins to the grid instant
  // epoch + (k+1) dt. It is computed as soon as step k's states are out, from the inputs that have arrived by
  // then (as before, when it ran at its instant: inputs were drained before the wait), and its states are held
  // until the wall clock reaches that instant (its deadline), so a state is never handed out before the instant
  // it is stamped with, nor later by the time the worker takes to compute its group.
  // Pacer tick k is step k+1. A worker more than the stall threshold behind skips whole state periods up to
  // the present, so the next state still falls on the grid.
  using Steady = std::chrono::steady_clock;
  const auto steady_at = [](std::int64_t mono_ns) { return Steady::time_point(std::chrono::nanoseconds(mono_ns)); };
  app::PacerConfig pace;
  pace.period = std::chrono::nanoseconds(dt_ns);
  pace.policy = app::OverrunPolicy::skip;
  pace.late_after = std::chrono::nanoseconds(stall_ns);
  pace.skip_unit = steps_per_state;
  app::Pacer pacer(steady_at(epoch_mono + dt_ns), pace);

  while (!stop.stop_requested()) {
    drain();
    const std::int64_t k = pacer.tick();
    const std::int64_t deadline = epoch_mono + (k + 1) * dt_ns;
    if (!config_.lockstep) {
      // The stamps say when a state was valid on this host's wall clock. If that clock steps (NTP, an
      // operator, a faked clock), the grid is moved onto it, still on whole state periods, so that the
      // readers see the step (a clock stepped back makes the states look old, and the gateway holds).
      const std::int64_t wall_minus_mono = clock_ns(CLOCK_REALTIME) - clock_ns(CLOCK_MONOTONIC);
      if (std::llabs(wall_minus_mono - (epoch_real - epoch_mono)) > state_period_ns) {
        epoch_real = (epoch_mono + wall_minus_mono) / state_period_ns * state_period_ns;
      }
    }
    const std::int64_t stamp = config_.lockstep ? clock_ns(CLOCK_REALTIME) : epoch_real + (k + 1) * dt_ns;
    w.fleet->step(stamp);
    if (!config_.lockstep) pacer.sleep();
    const bool handed_states = w.output.flush();
    const std::int64_t done = clock_ns(CLOCK_MONOTONIC);
    const std::int64_t next_deadline = deadline + dt_ns;
    const bool finished = config_.duration_s > 0 && w.fleet->time_s() >= config_.duration_s - 1e-9;
    {
      std::lock_guard lock(w.stats_mutex);
      ++w.stats.steps;
      if (handed_states) {
        ++w.stats.state_rounds;
        if (!config_.lockstep) {
          w.stats.state_lateness.add(done - deadline);
          if (done - deadline > state_period_ns) ++w.stats.missed_deadlines;
        }
        w.stats.cpu_s = static_cast<double>(clock_ns(CLOCK_THREAD_CPUTIME_ID)) * 1e-9;
      }
      if (!config_.lockstep && done > next_deadline) ++w.stats.late_steps;
    }
    if (finished) {
      std::lock_guard lock(w.stats_mutex);
      w.stats.cpu_s = static_cast<double>(clock_ns(CLOCK_THREAD_CPUTIME_ID)) * 1e-9;
      w.finished = true;
      return;
    }
    if (config_.lockstep) {
      pacer.advance(pacer.deadline());  // no wall deadlines: every step is on time
      continue;
    }
    const std::int64_t skipped = pacer.advance(steady_at(done));
    const auto now = Steady::now();
    if (skipped > 0) {
      stall(w, done - next_deadline, skipped, now);
    } else {
      recover_if_quiet(w, now);
    }
  }
  std::lock_guard lock(w.stats_mutex);
  w.stats.cpu_s = static_cast<double>(clock_ns(CLOCK_THREAD_CPUTIME_ID)) * 1e-9;
}

void FleetScheduler::stall(Worker& w, std::int64_t behind_ns, std::int64_t skipped_steps,
                           std::chrono::steady_clock::time_point now) {
  w.recent_stalls.push_back(now);
  while (!w.recent_stalls.empty() && now - w.recent_stalls.front() > config_.stall_window) w.recent_stalls.pop_front();
  bool became_behind = false;
  {
    std::lock_guard lock(w.stats_mutex);
    ++w.stats.stalls;
    w.stats.skipped_steps += static_cast<std::uint64_t>(skipped_steps);
    if (!w.stats.behind && static_cast<int>(w.recent_stalls.size()) >= config_.stalls_to_degrade)
      became_behind = w.stats.behind = true;
  }
  // Events per vehicle on the first stall of an episode and when the twins become "behind", not on every stall:
  // a worker of a hundred twins that stays behind must not flood the event log.
  if (became_behind || w.recent_stalls.size() == 1) {
    const double behind_ms = static_cast<double>(behind_ns) * 1e-6;
    const double skipped_ms = static_cast<double>(skipped_steps) * 1e3 / config_.fleet.control_rate_hz;
    for (const auto& v : w.vehicles)
      output_.event(msg::SEVERITY_WARNING, "twin.behind",
                    "worker " + std::to_string(w.index) + " fell " + std::to_string(behind_ms) +
                        " ms behind the wall clock; its twins skipped " + std::to_string(skipped_ms) +
                        " ms of the grid (" + std::to_string(w.recent_stalls.size()) + " stalls in the last " +
                        std::to_string(config_.stall_window.count() / 1000) + " s)",
                    v, 0);
  }
  if (became_behind) report_health();
}

void FleetScheduler::recover_if_quiet(Worker& w, std::chrono::steady_clock::time_point now) {
  if (w.recent_stalls.empty() || now - w.recent_stalls.back() <= config_.stall_window) return;
  w.recent_stalls.clear();
  bool was_behind;
  {
    std::lock_guard lock(w.stats_mutex);
    was_behind = w.stats.behind;
    w.stats.behind = false;
  }
  if (!was_behind) return;
  for (const auto& v : w.vehicles)
    output_.event(msg::SEVERITY_NOTICE, "twin.caught_up",
                  "no stall for " + std::to_string(config_.stall_window.count() / 1000) + " s", v, 0);
  report_health();
}

void FleetScheduler::report_health() {
  // Under the one lock, so two workers changing at once cannot hand over their lists out of order.
  std::lock_guard lock(mutex_);
  std::vector<std::string> behind;
  for (const auto& w : workers_) {
    std::lock_guard stats_lock(w->stats_mutex);
    if (w->stats.behind) behind.insert(behind.end(), w->vehicles.begin(), w->vehicles.end());
  }
  if (behind == last_behind_) return;
  last_behind_ = behind;
  health_.behind(behind, behind.empty() ? "" : std::to_string(behind.size()) + " twins behind the wall clock (repeated stalls): " +
                                                   join(behind, 160));
}

}  // namespace vdt::twin
