// bench_fleet: the cost per vehicle as the fleet of twins grows (N = 1, 10, 30, 100 by default), with the single
// twin measured in the same run as the baseline every ratio is taken against.
//
//  1. The twins alone (libs/twin FleetScheduler, no bus), real time and lockstep: CPU per vehicle, p99 lateness
//     of the 100 Hz states against their grid instants, missed deadlines, stalls, memory per vehicle, and in
//     lockstep the CPU per twin step and how much faster than real time the fleet flies.
//  2. The real flight-dynamics process on a real bus, one observer reading every vehicle: the process's CPU and
//     memory, the state rate each vehicle arrives at, its own lateness figures (its twins.stopped log line), and
//     the bus bandwidth (every byte over loopback; the benchmark runs in a private network namespace of its own,
//     `unshare -rn`, so nothing else is counted).
//  3. Watching one vehicle of the largest fleet: the observer's received bytes, samples and CPU with a plain
//     reader (the whole fleet) and with the content-filtered reader (services/bus FilteredReader), each beside
//     the bus with no observer at all.
//
// Run: bench_fleet [--seconds 5] [--sizes 1,10,30,100] [--plot docs/fleet_scaling.png] [--csv FILE]
//                  [--realtime-priority P]   (the twins' workers at SCHED_FIFO P, in both parts; needs
//                                             CAP_SYS_NICE outside a user namespace: with --no-netns)
#include <sched.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <net/if.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/bus/filtered_reader.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/plot/plot.hpp"
#include "vdt/testing/child_process.hpp"
#include "vdt/twin/fleet_scheduler.hpp"

namespace fs = std::filesystem;
namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace tw = vdt::twin;
using namespace std::chrono_literals;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// Resident memory of a process (kB), from /proc/PID/status.
double rss_kb(const std::string& pid = "self") {
  std::ifstream in("/proc/" + pid + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6));
  return 0.0;
}

// CPU seconds of another process (user + system), from /proc/PID/stat.
double child_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = all.rfind(')');
  if (close == std::string::npos) return 0.0;
  std::istringstream rest(all.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int i = 3; rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) {
      stime = std::stod(field);
      break;
    }
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// Bytes received on loopback in this network namespace.
std::optional<double> loopback_rx_bytes() {
  std::ifstream in("/proc/net/dev");
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    if (name != "lo") continue;
    std::istringstream fields(line.substr(colon + 1));
    double bytes = 0;
    fields >> bytes;
    return bytes;
  }
  return std::nullopt;
}

bool bring_loopback_up() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  ifreq req{};
  std::strncpy(req.ifr_name, "lo", IFNAMSIZ - 1);
  bool ok = ::ioctl(fd, SIOCGIFFLAGS, &req) == 0;
  req.ifr_flags = static_cast<short>(req.ifr_flags | IFF_UP | IFF_RUNNING);
  ok = ok && ::ioctl(fd, SIOCSIFFLAGS, &req) == 0;
  ::close(fd);
  return ok;
}

std::vector<tw::TwinConfig> vehicles(int n) {
  std::vector<tw::TwinConfig> out;
  for (int i = 0; i < n; ++i) {
    tw::TwinConfig t;
    t.id = "kp2-" + std::to_string(i + 1);
    t.start_ned = {0.0, 20.0 * i, 0.0};
    out.push_back(t);
  }
  return out;
}

class NullOutput : public tw::FleetOutput, public tw::FleetHealth {
 public:
  void state(const msg::VehicleState&) override { states.fetch_add(1, std::memory_order_relaxed); }
  void event(msg::Severity, const std::string&, const std::string&, const std::string&, std::uint32_t) override {}
  void behind(const std::vector<std::string>& v, const std::string&) override { behind_reports += v.empty() ? 0 : 1; }
  std::atomic<std::uint64_t> states{0};
  std::atomic<int> behind_reports{0};
};

struct TwinsRow {
  int n = 0;
  unsigned workers = 0;
  double cpu_per_vehicle_pct = 0, rate_hz = 0, p99_ms = 0, max_ms = 0, rss_per_vehicle_kb = 0;
  std::uint64_t missed = 0, late_steps = 0, stalls = 0;
  double lockstep_us_per_step = 0, lockstep_speedup = 0;
  std::string scheduling;  // the first worker's policy
};

TwinsRow measure_twins(int n, double seconds, const tw::VerifiedAeroDb& db, int priority) {
  TwinsRow row;
  row.n = n;
  {
    NullOutput out;
    tw::SchedulerConfig c;
    c.fleet.vehicles = vehicles(n);
    c.realtime_priority = priority;
    const double rss0 = rss_kb();
    tw::FleetScheduler twins(c, out, out);
    twins.offer(db);
    twins.set_active(db.db->info().id);
    twins.start();
    while (!twins.started()) std::this_thread::sleep_for(5ms);
    row.scheduling = twins.stats().front().scheduling;
    std::this_thread::sleep_for(500ms);  // settle: first steps, caches, page faults
    const double cpu0 = process_cpu_s(), t0 = now_s();
    const auto states0 = out.states.load();
    const auto before = twins.stats();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const double cpu1 = process_cpu_s(), t1 = now_s();
    const auto states1 = out.states.load();
    const auto after = twins.stats();
    row.rss_per_vehicle_kb = (rss_kb() - rss0) / n;
    twins.stop();
    row.workers = twins.workers();
    row.cpu_per_vehicle_pct = 100.0 * (cpu1 - cpu0) / (t1 - t0) / n;
    row.rate_hz = static_cast<double>(states1 - states0) / (t1 - t0) / n;
    // Lateness over the whole run, the first half second of settling included (the histogram is cumulative).
    tw::LatenessHistogram window;
    for (const auto& w : after) window.merge(w.state_lateness);
    row.p99_ms = static_cast<double>(window.quantile_ns(0.99)) * 1e-6;
    row.max_ms = static_cast<double>(window.max_ns()) * 1e-6;
    for (std::size_t i = 0; i < after.size(); ++i) {
      row.missed += after[i].missed_deadlines - before[i].missed_deadlines;
      row.late_steps += after[i].late_steps - before[i].late_steps;
      row.stalls += after[i].stalls - before[i].stalls;
    }
  }
  {
    NullOutput out;
    tw::SchedulerConfig c;
    c.fleet.vehicles = vehicles(n);
    c.lockstep = true;
    c.duration_s = n >= 30 ? 2.0 : 5.0;
    tw::FleetScheduler twins(c, out, out);
    twins.offer(db);
    twins.set_active(db.db->info().id);
    const double cpu0 = process_cpu_s(), t0 = now_s();
    twins.start();
    while (!twins.finished()) std::this_thread::sleep_for(1ms);
    const double cpu1 = process_cpu_s(), t1 = now_s();
    const double steps = c.duration_s * c.fleet.control_rate_hz * n;
    row.lockstep_us_per_step = (cpu1 - cpu0) / steps * 1e6;
    row.lockstep_speedup = c.duration_s / (t1 - t0);
  }
  return row;
}

struct BusRow {
  int n = 0;
  double fd_cpu_per_vehicle_pct = 0, fd_rss_mb = 0, rate_hz = 0, bandwidth_kbps = -1;
  double p99_ms = 0, max_ms = 0;
  std::uint64_t missed = 0, late_steps = 0, stalls = 0;
  std::string scheduling;  // the workers' policy, from flight-dynamics's twins.scheduling line
};

fs::path write_fd_config(const fs::path& dir, int n, int priority) {
  std::ofstream out(dir / ("fd-" + std::to_string(n) + ".yaml"));
  out << "flight_dynamics:\n  realtime_priority: " << priority
      << "\n  aerodb_file: " << (fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json").string()
      << "\n  gains: " << (fs::path(VDT_SOURCE_DIR) / "config" / "control" / "kp2_gains.yaml").string()
      << "\n  vehicles:\n";
  for (const auto& v : vehicles(n))
    out << "    - {id: " << v.id << ", start_ned_m: [0, " << v.start_ned.y() << ", 0]}\n";
  return dir / ("fd-" + std::to_string(n) + ".yaml");
}

// The figures flight-dynamics logs when it stops (one JSON line, event twins.stopped).
void read_stop_line(const std::string& log, BusRow& row) {
  std::istringstream lines(log);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("twins.scheduling") != std::string::npos) {
      const auto j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object()) {
        const auto& f = j.contains("workers") ? j : j.value("fields", nlohmann::json::object());
        row.scheduling = f.value("workers", std::string("?"));
      }
      continue;
    }
    if (line.find("twins.stopped") == std::string::npos) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      auto num = [&](const char* k) {
        const auto& v = j.contains(k) ? j.at(k) : j.at("fields").at(k);
        return v.is_string() ? std::stod(v.get<std::string>()) : v.get<double>();
      };
      row.p99_ms = num("state_lateness_p99_ms");
      row.max_ms = num("state_lateness_max_ms");
      row.missed = static_cast<std::uint64_t>(num("missed_deadlines"));
      row.stalls = static_cast<std::uint64_t>(num("stalls"));
      row.late_steps = static_cast<std::uint64_t>(num("late_control_steps"));
    } catch (const std::exception& e) {
      std::cerr << "bench_fleet: cannot read the twins.stopped line (" << e.what() << "): " << line << "\n";
    }
  }
}

struct Counter {
  void add(const msg::VehicleState& s) {
    std::lock_guard lock(mutex);
    ++per_vehicle[s.vehicle_id().c_str()];
    ++total;
  }
  std::size_t vehicles() {
    std::lock_guard lock(mutex);
    return per_vehicle.size();
  }
  std::uint64_t samples() {
    std::lock_guard lock(mutex);
    return total;
  }
  std::mutex mutex;
  std::map<std::string, std::uint64_t> per_vehicle;
  std::uint64_t total = 0;
};

// The stream QoS of the bus but with an infinite liveliness lease: Fast DDS 2.9 filters on the writer side only
// for such writers, so this topic shows what a content filter saves on the wire when the writer can filter.
constexpr bus::QosSpec kStreamWithoutLease{"stream, infinite lease", bus::Reliability::Reliable,
                                           bus::Durability::Volatile, 8, std::chrono::milliseconds(0)};
constexpr bus::Topic<msg::VehicleState> kUnleasedTopic{"vdt/bench/fleet/vehicle_state", kStreamWithoutLease,
                                                       "bench_fleet's own fleet stream, infinite lease"};

// --publish N: N vehicles' states at 100 Hz on kUnleasedTopic, the vehicle filter enabled, until stopped.
int publish(int n) {
  bus::ParticipantOptions o;
  o.name = "bench-fleet-publisher";
  o.domain_id = bus::resolve_domain_id(std::nullopt, std::nullopt);
  bus::Participant participant(o);
  bus::enable_vehicle_filter(participant);
  bus::Writer<msg::VehicleState> writer(participant, kUnleasedTopic);
  std::vector<msg::VehicleState> states(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) states[static_cast<std::size_t>(i)].vehicle_id("kp2-" + std::to_string(i + 1));
  std::cout << "publishing" << std::endl;
  auto next = std::chrono::steady_clock::now();
  for (std::uint32_t seq = 1;; ++seq) {
    next += 10ms;
    std::this_thread::sleep_until(next);
    for (auto& s : states) {
      s.sequence_number(seq);
      s.stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
      writer.write(s);
    }
  }
}

struct ObserverRow {
  std::string observer;
  double bytes_per_s = 0, observer_bytes_per_s = 0, samples_per_s = 0, cpu_pct = 0;
  std::size_t vehicles_seen = 0;
};

struct BusResult {
  std::vector<BusRow> rows;
  std::vector<ObserverRow> observers;
  int observed_fleet = 0;
};

// Watching one vehicle of the fleet on `topic`: the bus with no observer, then a plain reader, then the filtered
// one; each observer's bytes are what loopback carried beyond the bus without an observer.
void observe_one(bus::Participant& participant, const bus::Topic<msg::VehicleState>& topic, const std::string& qos,
                 double seconds, bool in_netns, std::vector<ObserverRow>& rows) {
  std::optional<double> quiet;
  auto phase = [&](const std::string& name, auto make) {
    Counter seen;
    [[maybe_unused]] auto reader = make(seen);
    std::this_thread::sleep_for(1500ms);  // discovery and matching settle
    const double pc0 = process_cpu_s(), pt0 = now_s();
    const auto pb0 = loopback_rx_bytes();
    const auto ps0 = seen.samples();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const double pc1 = process_cpu_s(), pt1 = now_s();
    const auto pb1 = loopback_rx_bytes();
    ObserverRow obs;
    obs.observer = qos + ": " + name;
    obs.samples_per_s = static_cast<double>(seen.samples() - ps0) / (pt1 - pt0);
    obs.cpu_pct = 100.0 * (pc1 - pc0) / (pt1 - pt0);
    obs.bytes_per_s = in_netns && pb0 && pb1 ? (*pb1 - *pb0) / (pt1 - pt0) : -1;
    if (!quiet) quiet = obs.bytes_per_s;
    obs.observer_bytes_per_s = obs.bytes_per_s >= 0 ? obs.bytes_per_s - *quiet : -1;
    obs.vehicles_seen = seen.vehicles();
    rows.push_back(obs);
  };
  phase("no observer", [](Counter&) { return 0; });
  phase("plain reader, whole fleet", [&](Counter& seen) {
    return std::make_unique<bus::Reader<msg::VehicleState>>(
        participant, topic, [&seen](const msg::VehicleState& s, const bus::SampleMeta& m) {
          if (m.valid_data) seen.add(s);
        });
  });
  phase("filtered reader, kp2-1", [&](Counter& seen) {
    return std::make_unique<bus::FilteredReader<msg::VehicleState>>(
        participant, topic, std::vector<std::string>{"kp2-1"},
        [&seen](const msg::VehicleState& s, const bus::SampleMeta& m) {
          if (m.valid_data) seen.add(s);
        });
  });
}

BusResult measure_bus(const std::vector<int>& sizes, double seconds, const fs::path& dir, bool in_netns, int priority) {
  BusResult result;
  bus::ParticipantOptions o;
  o.name = "bench-fleet-observer";
  o.domain_id = bus::resolve_domain_id(std::nullopt, std::nullopt);
  for (int n : sizes) {
    BusRow row;
    row.n = n;
    auto participant = std::make_unique<bus::Participant>(o);
    Counter all;
    auto reader = std::make_unique<bus::Reader<msg::VehicleState>>(
        *participant, bus::topics::twin_state, [&](const msg::VehicleState& s, const bus::SampleMeta& m) {
          if (m.valid_data) all.add(s);
        });
    vdt::testing::ChildProcess fd(vdt::testing::program_path("flight-dynamics"),
                                  {"--config", write_fd_config(dir, n, priority).string(), "--log-format", "json"});
    const double start = now_s();
    while (all.vehicles() < static_cast<std::size_t>(n) && now_s() - start < 60) std::this_thread::sleep_for(20ms);
    if (all.vehicles() < static_cast<std::size_t>(n)) {
      std::cerr << "bench_fleet: flight-dynamics with " << n << " twins: only " << all.vehicles()
                << " vehicles heard in 60 s\n" << fd.stderr_text() << "\n";
      continue;
    }
    std::this_thread::sleep_for(1s);
    const double c0 = child_cpu_s(fd.pid()), t0 = now_s();
    const auto b0 = loopback_rx_bytes();
    const auto s0 = all.samples();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const double c1 = child_cpu_s(fd.pid()), t1 = now_s();
    const auto b1 = loopback_rx_bytes();
    const auto s1 = all.samples();
    row.fd_cpu_per_vehicle_pct = 100.0 * (c1 - c0) / (t1 - t0) / n;
    row.fd_rss_mb = rss_kb(std::to_string(fd.pid())) / 1024.0;
    row.rate_hz = static_cast<double>(s1 - s0) / (t1 - t0) / n;
    if (in_netns && b0 && b1) row.bandwidth_kbps = (*b1 - *b0) / (t1 - t0) / 1024.0;

    if (n == sizes.back()) {
      result.observed_fleet = n;
      reader.reset();
      observe_one(*participant, bus::topics::twin_state, "bus stream QoS (1 s lease)", seconds, in_netns,
                  result.observers);
    }
    fd.signal(SIGTERM);
    fd.wait(20s);
    read_stop_line(fd.stderr_text(), row);
    reader.reset();
    participant.reset();
    result.rows.push_back(row);
  }
  // The same fleet size from a writer with an infinite lease, which Fast DDS 2.9 lets filter before sending.
  if (result.observed_fleet > 0) {
    vdt::testing::ChildProcess publisher(fs::read_symlink("/proc/self/exe"),
                                         {"--publish", std::to_string(result.observed_fleet)});
    publisher.wait_for_output("publishing", 20s);
    bus::Participant participant(o);
    observe_one(participant, kUnleasedTopic, "infinite lease", seconds, in_netns, result.observers);
    publisher.signal(SIGTERM);
    publisher.wait(10s);
  }
  return result;
}

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"bench_fleet: the cost per vehicle as the fleet of twins grows, the single twin as the baseline"};
  double seconds = 5.0;
  std::vector<int> sizes{1, 10, 30, 100};
  std::string plot_file, csv_file;
  bool no_netns = false, in_netns = false;
  int publish_n = 0;
  int priority = 0;
  cli.add_option("--seconds", seconds, "measurement window per fleet size")->check(CLI::Range(1.0, 120.0));
  cli.add_option("--sizes", sizes, "fleet sizes; the first is the baseline")->delimiter(',');
  cli.add_option("--plot", plot_file, "write the scaling charts to this PNG");
  cli.add_option("--csv", csv_file, "write the table as CSV");
  cli.add_flag("--no-netns", no_netns, "do not enter a private network namespace (no bandwidth figures)");
  cli.add_flag("--in-netns", in_netns, "(internal) already in the private network namespace");
  cli.add_option("--realtime-priority", priority, "SCHED_FIFO priority of the twins' workers (0: the default policy)")
      ->check(CLI::Range(0, 99));
  cli.add_option("--publish", publish_n, "(internal) publish this many vehicles at 100 Hz on the bench topic");
  CLI11_PARSE(cli, argc, argv);
  if (publish_n > 0) return publish(publish_n);
  if (sizes.empty() || sizes.front() != 1) std::cerr << "bench_fleet: the baseline is the first size, usually 1\n";

  if (!no_netns && !in_netns) {
    // A private network namespace (unprivileged, via a user namespace): loopback counts only this run's bus.
    std::vector<std::string> args{"unshare", "-rn", fs::read_symlink("/proc/self/exe").string(), "--in-netns"};
    for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
    std::vector<char*> cargs;
    for (auto& a : args) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    execvp("unshare", cargs.data());
    std::cerr << "bench_fleet: cannot enter a private network namespace (" << std::strerror(errno)
              << "); running without bandwidth figures\n";
  }
  if (in_netns && !bring_loopback_up()) {
    std::cerr << "bench_fleet: cannot bring loopback up in the private network namespace\n";
    return 1;
  }

  auto db = std::make_shared<const vdt::aero::AeroDb>(
      vdt::aero::read_aerodb(fs::path(VDT_BINARY_DIR) / "data" / "kp2_aerodb.json"));
  const tw::VerifiedAeroDb verified{db, "sha256:" + vdt::aero::content_checksum(*db)};
  std::cout << "bench_fleet: " << std::thread::hardware_concurrency() << " cores, " << seconds
            << " s per size, load average at start: ";
  {
    std::ifstream la("/proc/loadavg");
    std::string l;
    std::getline(la, l);
    std::cout << l << "\n";
  }

  std::vector<TwinsRow> twins;
  for (int n : sizes) {
    twins.push_back(measure_twins(n, seconds, verified, priority));
    std::cerr << "  twins alone, N=" << n << " done\n";
  }
  const fs::path dir = fs::temp_directory_path() / ("bench-fleet-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const BusResult bus_result = measure_bus(sizes, seconds, dir, in_netns, priority);
  fs::remove_all(dir);

  const TwinsRow& base = twins.front();
  std::cout << "\n## The twins alone (libs/twin FleetScheduler, workers = one per core, " << base.scheduling
            << "), baseline N=" << base.n << "\n\n"
            << "| N | workers | CPU/vehicle % core | ratio | states/vehicle/s | p99 lateness ms | max ms | missed 100 Hz "
               "deadlines | late 500 Hz steps | stalls | memory/vehicle kB | lockstep CPU us/step | ratio | lockstep x "
               "real time |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : twins)
    std::cout << "| " << r.n << " | " << r.workers << " | " << fixed(r.cpu_per_vehicle_pct, 2) << " | "
              << fixed(r.cpu_per_vehicle_pct / base.cpu_per_vehicle_pct, 2) << " | " << fixed(r.rate_hz, 1) << " | "
              << fixed(r.p99_ms, 2) << " | " << fixed(r.max_ms, 1) << " | " << r.missed << " | " << r.late_steps << " | "
              << r.stalls << " | " << fixed(r.rss_per_vehicle_kb, 0) << " | " << fixed(r.lockstep_us_per_step, 2) << " | "
              << fixed(r.lockstep_us_per_step / base.lockstep_us_per_step, 2) << " | " << fixed(r.lockstep_speedup, 1)
              << " |\n";

  if (!bus_result.rows.empty()) {
    const BusRow& b = bus_result.rows.front();
    std::cout << "\n## flight-dynamics on the bus, one observer of every vehicle (workers: " << b.scheduling
              << "), baseline N=" << b.n << "\n\n"
              << "| N | CPU/vehicle % core | ratio | RSS MB | states/vehicle/s at the observer | p99 lateness ms | max ms "
                 "| missed 100 Hz deadlines | late 500 Hz steps | stalls | bus kB/s | kB/s per vehicle | ratio |\n"
              << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : bus_result.rows)
      std::cout << "| " << r.n << " | " << fixed(r.fd_cpu_per_vehicle_pct, 2) << " | "
                << fixed(r.fd_cpu_per_vehicle_pct / b.fd_cpu_per_vehicle_pct, 2) << " | " << fixed(r.fd_rss_mb, 1)
                << " | " << fixed(r.rate_hz, 1) << " | " << fixed(r.p99_ms, 2) << " | " << fixed(r.max_ms, 1) << " | "
                << r.missed << " | " << r.late_steps << " | " << r.stalls << " | " << (r.bandwidth_kbps < 0 ? "n/a" : fixed(r.bandwidth_kbps, 0))
                << " | " << (r.bandwidth_kbps < 0 ? "n/a" : fixed(r.bandwidth_kbps / r.n, 1)) << " | "
                << (r.bandwidth_kbps < 0 ? "n/a" : fixed((r.bandwidth_kbps / r.n) / (b.bandwidth_kbps / b.n), 2))
                << " |\n";
  }
  if (!bus_result.observers.empty()) {
    std::cout << "\n## Watching one vehicle of " << bus_result.observed_fleet << " (each observer's bytes: loopback "
              << "beyond the bus without an observer)\n\n| writer QoS: observer | vehicles seen | samples/s | "
                 "loopback bytes/s | observer's bytes/s | ratio to the plain reader | observer CPU % core |\n"
                 "|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < bus_result.observers.size(); ++i) {
      const auto& o = bus_result.observers[i];
      const auto& plain = bus_result.observers[i - i % 3 + 1];  // groups of three: none, plain, filtered
      std::cout << "| " << o.observer << " | " << o.vehicles_seen << " | " << fixed(o.samples_per_s, 0) << " | "
                << (o.bytes_per_s < 0 ? "n/a" : fixed(o.bytes_per_s, 0)) << " | "
                << (o.bytes_per_s < 0 ? "n/a" : fixed(o.observer_bytes_per_s, 0)) << " | "
                << (plain.observer_bytes_per_s > 0 && i % 3 ? fixed(o.observer_bytes_per_s / plain.observer_bytes_per_s, 3)
                                                            : "-")
                << " | " << fixed(o.cpu_pct, 2) << " |\n";
    }
  }
  const auto& largest = twins.back();
  std::cout << "\nTarget (2 cores): " << largest.n << " twins in real time at 100 Hz with no missed deadline and p99 "
            << "under 2 ms: twins alone p99 " << fixed(largest.p99_ms, 2) << " ms, " << largest.missed
            << " missed deadlines, " << largest.stalls << " stalls -> "
            << (largest.missed == 0 && largest.stalls == 0 && largest.p99_ms < 2.0 ? "MET" : "NOT MET");
  if (!bus_result.rows.empty()) {
    const auto& r = bus_result.rows.back();
    std::cout << "; flight-dynamics on the bus p99 " << fixed(r.p99_ms, 2) << " ms, " << r.missed
              << " missed deadlines, " << r.stalls << " stalls -> "
              << (r.missed == 0 && r.stalls == 0 && r.p99_ms < 2.0 ? "MET" : "NOT MET");
  }
  std::cout << "\n";

  if (!csv_file.empty()) {
    std::ofstream csv(csv_file);
    csv << "n,workers,cpu_per_vehicle_pct,p99_ms,max_ms,missed,stalls,rss_per_vehicle_kb,lockstep_us_per_step,"
           "fd_cpu_per_vehicle_pct,fd_rss_mb,fd_p99_ms,fd_missed,fd_stalls,bus_kbps\n";
    for (std::size_t i = 0; i < twins.size(); ++i) {
      const auto& t = twins[i];
      csv << t.n << ',' << t.workers << ',' << t.cpu_per_vehicle_pct << ',' << t.p99_ms << ',' << t.max_ms << ','
          << t.missed << ',' << t.stalls << ',' << t.rss_per_vehicle_kb << ',' << t.lockstep_us_per_step;
      const BusRow* b = nullptr;
      for (const auto& r : bus_result.rows)
        if (r.n == t.n) b = &r;
      if (b)
        csv << ',' << b->fd_cpu_per_vehicle_pct << ',' << b->fd_rss_mb << ',' << b->p99_ms << ',' << b->missed << ','
            << b->stalls << ',' << b->bandwidth_kbps;
      csv << "\n";
    }
  }
  if (!plot_file.empty()) {
    namespace plot = vdt::plot;
    std::vector<double> n, cpu, cpu_fd, p99, p99_fd, bw;
    for (const auto& t : twins) {
      n.push_back(t.n);
      cpu.push_back(t.cpu_per_vehicle_pct);
      p99.push_back(t.p99_ms);
      const BusRow* b = nullptr;
      for (const auto& r : bus_result.rows)
        if (r.n == t.n) b = &r;
      cpu_fd.push_back(b ? b->fd_cpu_per_vehicle_pct : NAN);
      p99_fd.push_back(b ? b->p99_ms : NAN);
      bw.push_back(b && b->bandwidth_kbps >= 0 ? b->bandwidth_kbps / b->n : NAN);
    }
    plot::Chart c1({"CPU per vehicle against the fleet size", {"twins (N)", std::nullopt, std::nullopt}, {"% of one core per vehicle", 0.0, std::nullopt}});
    c1.add({"twins alone (FleetScheduler)", n, cpu, plot::kBlue});
    c1.add({"flight-dynamics on the bus", n, cpu_fd, plot::kOrange});
    plot::Chart c2({"p99 lateness of the 100 Hz states against their grid instants", {"twins (N)", std::nullopt, std::nullopt}, {"ms", 0.0, std::nullopt}});
    c2.add({"twins alone", n, p99, plot::kBlue});
    c2.add({"flight-dynamics on the bus", n, p99_fd, plot::kOrange});
    c2.add({"target 2 ms", {n.front(), n.back()}, {2.0, 2.0}, plot::kVermillion, 1});
    plot::Chart c3({"bus bandwidth per vehicle (loopback, one observer of every vehicle)", {"twins (N)", std::nullopt, std::nullopt},
                    {"kB/s per vehicle", 0.0, std::nullopt}});
    c3.add({"bus", n, bw, plot::kGreen});
    plot::save_stacked_png({c1, c2, c3}, plot_file);
    std::cout << "plot: " << plot_file << "\n";
  }
  return 0;
}
