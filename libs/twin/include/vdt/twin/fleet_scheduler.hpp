// The twins of a fleet spread over worker threads, each worker flying its own group of twins (a libs/twin
// Fleet, with all its rules) on its own absolute deadlines, so a twin that falls behind delays only the twins
// of its own worker. Without the bus: the owner feeds it what arrives (from any thread) and publishes what the
// FleetOutput is handed (from the worker threads, so the output must be thread-safe).
//
// The grid: every worker starts its deadlines on the same instant of the wall clock's state grid (a multiple of
// the state period since the epoch), and a state is stamped with its grid instant, not with when it was
// computed, so the states of every twin on every worker sit on one 100 Hz grid. A worker computes a step as
// soon as the previous one's states are out and holds its states until their instant: they leave on the grid,
// not as late as the worker's last twin takes to compute. A worker late by less than the
// stall threshold catches up by stepping without sleeping; one further behind (a stall) skips ahead by whole
// state periods, so its stamps stay on the grid, and says so in an Event naming its vehicles. Repeated stalls
// (3 in 10 s) make those vehicles "behind" for FleetHealth (the service turns that into DEGRADED naming them).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "vdt/twin/fleet.hpp"
#include "vdt/twin/lateness.hpp"

namespace vdt::twin {

// 0: one worker per core; never more workers than vehicles, never fewer than one.
unsigned resolve_workers(unsigned requested, std::size_t vehicles);
// The vehicles dealt round robin onto `workers` groups in configured order (group g holds g, g+W, g+2W ...), so
// groups differ by at most one twin.
std::vector<std::vector<TwinConfig>> partition_vehicles(const std::vector<TwinConfig>& vehicles, unsigned workers);

struct SchedulerConfig {
  FleetConfig fleet;
  unsigned workers = 0;    // 0: one per core
  bool lockstep = false;   // as fast as possible, stamped with the wall clock when computed
  double duration_s = 0;   // simulated seconds each worker flies; 0: until stopped
  // Behind by more than this (and at least 10 control periods) is a stall: skip ahead instead of racing.
  std::chrono::milliseconds stall_threshold{100};
  int stalls_to_degrade = 3;                   // within stall_window
  std::chrono::milliseconds stall_window{10'000};
  // Realtime only: the workers ask for SCHED_FIFO at this priority (1..99), as PX4 runs its modules, so that
  // a twin's deadline is not lost to the observers and bus threads sharing its cores. 0: the default policy.
  // Refused (no CAP_SYS_NICE, a user namespace): the worker runs on the default policy and says so in its
  // stats. Never in lockstep, where a worker computes without sleeping and would starve its core.
  int realtime_priority = 0;
};

// The owner hears which twins cannot keep up with the wall clock.
class FleetHealth {
 public:
  virtual ~FleetHealth() = default;
  // Called on every change, from a worker thread: the vehicles now behind (empty: every twin keeps up), and a
  // detail of at most about 220 characters naming them (the first names, then how many more).
  virtual void behind(const std::vector<std::string>& vehicles, const std::string& detail) = 0;
};

struct WorkerStats {
  std::vector<std::string> vehicles;
  std::uint64_t steps = 0;             // control steps flown
  std::uint64_t state_rounds = 0;      // steps that handed out the group's states
  // Realtime only. A missed deadline is a state round handed out after the next grid instant (more than one
  // state period late): the 100 Hz deadline a consumer sees. A late step is a control step not done by the next
  // control step's deadline (2 ms at 500 Hz), which the worker absorbs by stepping without sleeping.
  std::uint64_t missed_deadlines = 0;
  std::uint64_t late_steps = 0;
  std::uint64_t stalls = 0;            // times it skipped ahead
  std::uint64_t skipped_steps = 0;     // grid steps skipped by those stalls
  LatenessHistogram state_lateness;    // grid instant of a state round -> its states handed out (realtime only)
  std::string scheduling;              // the policy the worker runs under, and why not the one asked for
  double cpu_s = 0.0;                  // CPU time of the worker thread
  bool behind = false;
};

class FleetScheduler {
 public:
  FleetScheduler(SchedulerConfig config, FleetOutput& output, FleetHealth& health);
  ~FleetScheduler();  // stops and joins the workers
  FleetScheduler(const FleetScheduler&) = delete;
  FleetScheduler& operator=(const FleetScheduler&) = delete;

  // Inputs, from any thread; each goes to the worker flying the vehicle named (or to every worker), and is
  // applied between two of its steps.
  void offer(const VerifiedAeroDb& db);
  void set_active(const std::string& db_id);
  void withdraw(const std::string& db_id);
  void select(const msg::AeroDbSelection& selection);
  void command(const msg::OperatorCommand& command);
  void reanchor(const msg::VehicleState& aircraft);

  void start();  // starts the worker threads (inputs given before are applied first)
  void stop();   // idempotent

  unsigned workers() const noexcept { return static_cast<unsigned>(workers_.size()); }
  bool started() const;   // every worker's twins have started
  bool finished() const;  // every worker has flown duration_s (never when duration_s is 0)
  std::string waiting_for() const;
  // The worker flying a vehicle, or -1.
  int worker_of(const std::string& vehicle_id) const;
  std::vector<WorkerStats> stats() const;
  // Runs `f` on the worker flying `vehicle_id` between two steps (tests, tools): the twins are the worker's.
  void post(const std::string& vehicle_id, std::function<void(Fleet&)> f);

 private:
  struct Worker;
  class WorkerOutput;
  void post_to(Worker& w, std::function<void(Fleet&)> f);
  void post_to_all(const std::function<void(Fleet&)>& f);
  void run(Worker& w, std::stop_token stop);
  void stall(Worker& w, std::int64_t behind_ns, std::int64_t skipped_steps, std::chrono::steady_clock::time_point now);
  void recover_if_quiet(Worker& w, std::chrono::steady_clock::time_point now);
  void report_health();

  SchedulerConfig config_;
  FleetOutput& output_;
  FleetHealth& health_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::map<std::string, std::size_t> worker_of_;
  mutable std::mutex mutex_;  // guards offered_, active_id_, last_behind_
  std::set<std::string> offered_;
  std::string active_id_;
  std::vector<std::string> last_behind_;
  bool running_ = false;
};

}  // namespace vdt::twin
