// libs/twin's FleetScheduler without the bus: the twins dealt over worker threads, every state on the one
// 100 Hz grid of the wall clock, commands reaching only the twin they name, and a twin whose worker falls
// behind reported (an Event naming it, FleetHealth "behind") while the twins of the other worker keep every
// deadline of the grid.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <future>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/twin/fleet_scheduler.hpp"

namespace vdt::twin {
namespace {

using namespace std::chrono_literals;

VerifiedAeroDb load_handbook() {
  auto db = std::make_shared<const aero::AeroDb>(aero::read_aerodb(std::string(VDT_BINARY_DIR) + "/data/kp2_aerodb.json"));
  return {db, "sha256:" + aero::content_checksum(*db)};
}

// Thread-safe recorder of what the workers hand out; `slow` makes the state of one vehicle take that long to
// hand out, as a stuck writer or a twin too heavy for its worker would.
class Recorder : public FleetOutput, public FleetHealth {
 public:
  void state(const msg::VehicleState& s) override {
    const std::string id = s.vehicle_id().c_str();
    if (id == slow_vehicle) std::this_thread::sleep_for(slow_by);
    std::lock_guard lock(mutex);
    stamps[id].push_back(s.stamp_ns());
    last[id] = s;
  }
  void event(msg::Severity, const std::string& code, const std::string&, const std::string& vehicle,
             std::uint32_t) override {
    std::lock_guard lock(mutex);
    events.emplace_back(code, vehicle);
  }
  void behind(const std::vector<std::string>& vehicles, const std::string& detail) override {
    std::lock_guard lock(mutex);
    health.push_back(vehicles);
    health_detail = detail;
  }
  bool saw(const std::string& code, const std::string& vehicle) {
    std::lock_guard lock(mutex);
    for (const auto& [c, v] : events)
      if (c == code && v == vehicle) return true;
    return false;
  }

  std::string slow_vehicle;
  std::chrono::milliseconds slow_by{0};
  std::mutex mutex;
  std::map<std::string, std::vector<std::int64_t>> stamps;
  std::map<std::string, msg::VehicleState> last;
  std::vector<std::pair<std::string, std::string>> events;
  std::vector<std::vector<std::string>> health;
  std::string health_detail;
};

SchedulerConfig fleet_of(int n, unsigned workers) {
  SchedulerConfig c;
  for (int i = 0; i < n; ++i) {
    TwinConfig t;
    t.id = "kp2-" + std::to_string(i + 1);
    t.start_ned = {0.0, 20.0 * i, 0.0};
    c.fleet.vehicles.push_back(t);
  }
  c.workers = workers;
  return c;
}

void wait_until(FleetScheduler& s, const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!done() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(10ms);
  (void)s;
}

TEST(FleetPartition, DealsTheVehiclesRoundRobinAndNeverMoreWorkersThanVehicles) {
  const auto c = fleet_of(10, 3);
  const auto groups = partition_vehicles(c.fleet.vehicles, 3);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].size(), 4u);
  EXPECT_EQ(groups[1].size(), 3u);
  EXPECT_EQ(groups[2].size(), 3u);
  std::set<std::string> all;
  for (const auto& g : groups)
    for (const auto& v : g) EXPECT_TRUE(all.insert(v.id).second) << v.id << " dealt twice";
  EXPECT_EQ(all.size(), 10u);
  EXPECT_EQ(groups[1][0].id, "kp2-2");
  EXPECT_EQ(resolve_workers(8, 3), 3u);
  EXPECT_EQ(resolve_workers(2, 100), 2u);
  EXPECT_GE(resolve_workers(0, 100), 1u);
  EXPECT_EQ(resolve_workers(0, 1), 1u);
  EXPECT_THROW(partition_vehicles(c.fleet.vehicles, 0), std::invalid_argument);
}

TEST(FleetScheduler, FliesManyTwinsOverWorkersOnOneGridEachFromItsOwnCommands) {
  Recorder rec;
  auto config = fleet_of(8, 2);
  FleetScheduler twins(config, rec, rec);
  ASSERT_EQ(twins.workers(), 2u);
  EXPECT_NE(twins.worker_of("kp2-1"), twins.worker_of("kp2-2"));
  EXPECT_EQ(twins.worker_of("nobody"), -1);
  twins.start();
  EXPECT_FALSE(twins.started());
  EXPECT_EQ(twins.waiting_for(), "the active database from aerodb-service");
  const auto db = load_handbook();
  twins.offer(db);
  twins.set_active(db.db->info().id);
  wait_until(twins, [&] { return twins.started(); }, 10s);
  ASSERT_TRUE(twins.started());
  msg::OperatorCommand takeoff;
  takeoff.vehicle_id("kp2-6");
  takeoff.operator_id("test");
  takeoff.sequence_number(1);
  takeoff.stamp_ns(1);
  takeoff.kind(msg::COMMAND_KIND_TAKEOFF);
  takeoff.takeoff_altitude_m(10.0);
  twins.command(takeoff);
  std::this_thread::sleep_for(1500ms);
  twins.stop();

  std::lock_guard lock(rec.mutex);
  ASSERT_EQ(rec.stamps.size(), 8u);
  for (const auto& [id, stamps] : rec.stamps) {
    ASSERT_GT(stamps.size(), 50u) << id;
    for (std::size_t i = 0; i < stamps.size(); ++i) {
      EXPECT_EQ(stamps[i] % 10'000'000, 0) << id << ": state " << i << " is off the 10 ms grid";
      if (i > 0) {
        EXPECT_GT(stamps[i], stamps[i - 1]) << id;
      }
    }
  }
  // Both workers started on the same grid instant or within a few periods of each other.
  EXPECT_LE(std::abs(rec.stamps["kp2-1"].front() - rec.stamps["kp2-2"].front()), 100'000'000);
  EXPECT_TRUE(rec.last["kp2-6"].armed()) << "kp2-6 armed for its take-off";
  for (const auto& [id, s] : rec.last)
    if (id != "kp2-6") {
      EXPECT_FALSE(s.armed()) << id << " was never commanded";
    }
  bool accepted = false;
  for (const auto& [code, v] : rec.events) accepted |= code == "command.accepted" && v == "kp2-6";
  EXPECT_TRUE(accepted);
  std::uint64_t steps = 0;
  for (const auto& w : twins.stats()) steps += w.steps;
  EXPECT_GT(steps, 2u * 300u);
}

TEST(FleetScheduler, ATwinThatFallsBehindIsReportedWithoutDelayingTheOtherWorker) {
  Recorder rec;
  rec.slow_vehicle = "kp2-1";
  rec.slow_by = 40ms;  // four state periods per state: its worker cannot keep up
  auto config = fleet_of(2, 2);
  config.stall_window = 3000ms;
  FleetScheduler twins(config, rec, rec);
  ASSERT_NE(twins.worker_of("kp2-1"), twins.worker_of("kp2-2"));
  const auto db = load_handbook();
  twins.offer(db);
  twins.set_active(db.db->info().id);
  twins.start();
  wait_until(twins, [&] { return twins.started(); }, 10s);
  wait_until(twins, [&] { std::lock_guard l(rec.mutex); return !rec.health.empty(); }, 5s);
  std::this_thread::sleep_for(1s);
  twins.stop();

  EXPECT_TRUE(rec.saw("twin.behind", "kp2-1"));
  EXPECT_FALSE(rec.saw("twin.behind", "kp2-2"));
  {
    std::lock_guard lock(rec.mutex);
    ASSERT_FALSE(rec.health.empty()) << "the slow twin was never reported behind";
    EXPECT_EQ(rec.health.front(), std::vector<std::string>{"kp2-1"});
    EXPECT_NE(rec.health_detail.find("kp2-1"), std::string::npos);
    // The slow twin's states stay on the grid even though it skips periods.
    for (auto s : rec.stamps["kp2-1"]) EXPECT_EQ(s % 10'000'000, 0);
    // The other twin kept every instant of the grid: no gap between consecutive states.
    const auto& fast = rec.stamps["kp2-2"];
    ASSERT_GT(fast.size(), 50u);
    for (std::size_t i = 1; i < fast.size(); ++i) ASSERT_EQ(fast[i] - fast[i - 1], 10'000'000) << "gap at " << i;
  }
  const auto stats = twins.stats();
  const auto& slow = stats[static_cast<std::size_t>(twins.worker_of("kp2-1"))];
  const auto& fast = stats[static_cast<std::size_t>(twins.worker_of("kp2-2"))];
  EXPECT_GE(slow.stalls, 3u);
  EXPECT_TRUE(slow.behind);
  EXPECT_EQ(fast.stalls, 0u);
  EXPECT_EQ(fast.skipped_steps, 0u);
  EXPECT_FALSE(fast.behind);
}

TEST(FleetScheduler, LockstepFliesTheDurationOnEveryWorker) {
  Recorder rec;
  auto config = fleet_of(3, 2);
  config.lockstep = true;
  config.duration_s = 2.0;
  FleetScheduler twins(config, rec, rec);
  const auto db = load_handbook();
  twins.offer(db);
  twins.set_active(db.db->info().id);
  twins.start();
  wait_until(twins, [&] { return twins.finished(); }, 30s);
  ASSERT_TRUE(twins.finished());
  std::lock_guard lock(rec.mutex);
  for (const auto& [id, stamps] : rec.stamps) EXPECT_EQ(stamps.size(), 200u) << id;
  for (const auto& w : twins.stats()) EXPECT_EQ(w.steps, 1000u);
}

// A worker asked for SCHED_FIFO runs under it where the process may (root, CAP_SYS_NICE, an RLIMIT_RTPRIO),
// and otherwise flies on the default policy and says why: what its stats say is what the kernel reports for
// the worker's own thread. Lockstep never asks.
TEST(FleetScheduler, WorkersRunUnderTheRealTimePolicyAskedForOrSayWhyNot) {
  const auto db = load_handbook();
  for (const bool lockstep : {false, true}) {
    Recorder rec;
    auto config = fleet_of(2, 2);
    config.realtime_priority = 20;
    config.lockstep = lockstep;
    FleetScheduler twins(config, rec, rec);
    twins.offer(db);
    twins.set_active(db.db->info().id);
    twins.start();
    wait_until(twins, [&] { return twins.started(); }, 20s);
    ASSERT_TRUE(twins.started());
    for (const std::string id : {"kp2-1", "kp2-2"}) {
      std::promise<std::pair<int, int>> seen;
      twins.post(id, [&seen](Fleet&) {
        sched_param p{};
        int policy = 0;
        pthread_getschedparam(pthread_self(), &policy, &p);
        seen.set_value({policy, p.sched_priority});
      });
      auto f = seen.get_future();
      ASSERT_EQ(f.wait_for(10s), std::future_status::ready) << id;
      const auto [policy, priority] = f.get();
      const std::string said = twins.stats()[static_cast<std::size_t>(twins.worker_of(id))].scheduling;
      if (lockstep) {
        EXPECT_EQ(policy, SCHED_OTHER) << id;
        EXPECT_EQ(said, "SCHED_OTHER") << id;
      } else if (policy == SCHED_FIFO) {
        EXPECT_EQ(priority, 20) << id;
        EXPECT_EQ(said, "SCHED_FIFO 20") << id;
      } else {
        EXPECT_EQ(policy, SCHED_OTHER) << id;
        EXPECT_EQ(said.rfind("SCHED_OTHER (SCHED_FIFO 20 refused: ", 0), 0u) << id << ": " << said;
      }
    }
  }
}

}  // namespace
}  // namespace vdt::twin
