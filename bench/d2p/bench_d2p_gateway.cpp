// d2p-gateway benchmark: how fresh is the twin state a setpoint carries when it reaches the aircraft, for both
// setpoint triggers (setpoint_trigger: timer | twin_arrival), beside the bus alone, measured in the same run.
//
// The bench publishes each of N twins (vehicle ids v0..vN-1) at 100 Hz on vdt/twin/vehicle_state, stamping
// each sample with the wall clock just before the write; its sample number modulo 1000 rides in vy (velocity
// + yaw mask), so each SET_POSITION_TARGET_LOCAL_NED names the twin sample it was made from. N scripted
// aircraft on loopback UDP (ACCEPTED to everything, HEARTBEAT 2 Hz, LOCAL_POSITION_NED 10 Hz) receive the
// setpoints; latency = receive time at the aircraft - the twin sample's stamp.
//
// Per fleet size, three designs in turn (each with a fresh process and fresh aircraft sockets, measured over
// a window once every aircraft is engaged; --rounds R repeats the sequence and pools the samples so that a
// change of machine load falls on all three):
//   - bus:           the named baseline, the bus latency alone. A child process (this program with
//                    --bus-probe DIR) with the gateway's reader of the twin topic (same participant profile and
//                    QoS) notes the arrival of every twin sample in its listener: wall clock - stamp, the same
//                    clock as the aircraft's. No gateway logic and no UDP hop, so the floor for any design.
//   - timer:         the real d2p-gateway, setpoint_trigger: timer (a 30 Hz tick samples the newest state).
//   - twin_arrival:  the real d2p-gateway, setpoint_trigger: twin_arrival (the sample that falls due is sent).
// Printed: p50/p99/max twin stamp -> datagram [ms] and their ratio to the bus's, the setpoint rate per
// vehicle (mean, slowest vehicle), the longest gap between two setpoints of a vehicle (PX4 needs < 0.5 s),
// the CPU per vehicle of the child (utime + stime from /proc/<pid>/stat).
//
//   build/bench/bench_d2p_gateway [--vehicles 1,100] [--seconds 10] [--twin-rate 100] [--rounds 1]
//                                 [--designs bus,timer,twin_arrival]   (bus, the baseline, is always one)
//                                 [--breakdown]   (also subscribes to vdt/d2p/control_setpoint: twin stamp ->
//                                                  the gateway making the setpoint, from its stamp_ns)
//                                 [--realtime-priority P]   (SCHED_FIFO P for the gateway's stream, receive
//                                                  and twin hand-over threads, as config/d2p-gateway.yaml ships,
//                                                  for the bus probe's listener, and for this program's twin
//                                                  publisher and aircraft, as flight-dynamics and PX4 run;
//                                                  0, the default, keeps every thread on the default policy)
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "vdt/app/realtime.hpp"
#include "vdt/app/stop_signal.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/mavlink/mavlink.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"
#include "vdt/testing/child_process.hpp"

namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace mav = vdt::mavlink;
namespace mr = vdt::mavlink_router;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Steady = std::chrono::steady_clock;

namespace {

constexpr std::uint32_t kCodes = 1000;  // twin sample numbers modulo this ride in vy as code * 1 mm/s

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::clamp(p * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  return v[i];
}

double process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  const auto close = s.rfind(')');
  if (close == std::string::npos) return NAN;
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  double ut = 0, st = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) ut = std::stod(field);
    if (i == 15) st = std::stod(field);
  }
  return (ut + st) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// The vehicle index of "v<i>", or -1.
long vehicle_index(const char* id) {
  if (id[0] != 'v') return -1;
  char* end = nullptr;
  const long i = std::strtol(id + 1, &end, 10);
  return end != id + 1 && *end == '\0' ? i : -1;
}

// --bus-probe DIR [P]: the bus alone. The gateway's reader of the twin topic; while DIR/record exists, each
// sample's arrival (vehicle index, wall clock, wall clock - stamp) is kept; DIR/ready appears once samples
// flow; at SIGTERM the arrivals go to DIR/bus-arrivals.txt. With P, the listener's thread asks for SCHED_FIFO
// P as the gateway's does, so the floor is taken under the same policy as the designs.
int run_bus_probe(const fs::path& dir, int domain, int priority) {
  vdt::app::StopSignal stop;
  bus::ParticipantOptions o;
  o.name = "bench-bus-probe";
  o.domain_id = domain;
  bus::Participant p(o);
  struct Arrival {
    long vehicle;
    std::int64_t at, latency;
  };
  std::mutex m;
  std::vector<Arrival> arrivals;
  std::atomic<bool> recording{false};
  std::atomic<std::uint64_t> received{0};
  bus::Reader<msg::VehicleState> reader(p, bus::topics::twin_state, [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
    const std::int64_t at = wall_ns();
    vdt::app::enter_realtime_once(priority);
    if (!meta.valid_data || s.source() != msg::STATE_SOURCE_TWIN) return;
    const long i = vehicle_index(s.vehicle_id().c_str());
    if (i < 0) return;
    received.fetch_add(1, std::memory_order_relaxed);
    if (!recording.load(std::memory_order_relaxed)) return;
    std::lock_guard lock(m);
    arrivals.push_back({i, at, at - s.stamp_ns()});
  });
  bool ready = false;
  while (!stop.wait_for(10ms)) {
    if (!ready && received.load() >= 50) {
      std::ofstream(dir / "ready") << "ready\n";
      ready = true;
    }
    recording = fs::exists(dir / "record");
  }
  std::lock_guard lock(m);
  std::ofstream out(dir / "bus-arrivals.txt");
  for (const auto& a : arrivals) out << a.vehicle << ' ' << a.at << ' ' << a.latency << '\n';
  return out ? 0 : 1;
}

// What one design delivered during its window.
struct Window {
  std::mutex m;
  bool recording = false;
  std::vector<double> latency_ms;
  std::vector<std::vector<std::int64_t>> arrivals;  // per vehicle, wall ns
};

// The twin samples' stamps, per vehicle and code, written by the twin publisher.
using Published = std::vector<std::vector<std::atomic<std::int64_t>>>;

// N scripted aircraft, all served by one thread.
class Fleet {
 public:
  Fleet(std::size_t n, const Published& published, Window& window, int priority)
      : published_(published), window_(window) {
    for (std::size_t i = 0; i < n; ++i) aircraft_.push_back(std::make_unique<Aircraft>());
    thread_ = std::jthread([this, priority](std::stop_token s) {
      vdt::app::enter_realtime(priority);
      loop(s);
    });
  }
  std::uint16_t port(std::size_t i) const { return aircraft_[i]->socket.local_address().port; }
  std::size_t armed() const {
    std::size_t n = 0;
    for (const auto& a : aircraft_) n += a->armed.load();
    return n;
  }

 private:
  struct Aircraft {
    mr::UdpSocket socket{mr::loopback(0)};
    mav::Sender sender{1, 1};
    mav::StreamParser parser;
    std::optional<mr::Ipv4Address> peer;
    std::atomic<bool> armed{false};
    std::uint32_t mode = mav::encode_px4_custom_mode(mav::px4_mode::posctl);
    template <class M>
    void send(const M& m) {
      const auto f = sender.encode(m);
      (void)socket.send_to(f.bytes(), *peer);
    }
  };

  void record(std::size_t vehicle, std::uint32_t code, std::int64_t at) {
    if (vehicle >= published_.size() || code >= kCodes) return;
    const std::int64_t pub = published_[vehicle][code].load();
    std::lock_guard lock(window_.m);
    if (!window_.recording || pub <= 0) return;
    window_.latency_ms.push_back(static_cast<double>(at - pub) * 1e-6);
    window_.arrivals[vehicle].push_back(at);
  }

  void loop(std::stop_token stop) {
    std::vector<pollfd> fds;
    for (const auto& a : aircraft_) fds.push_back({a->socket.fd(), POLLIN, 0});
    std::vector<std::uint8_t> buf(65536);
    auto next_hb = Steady::now(), next_pos = Steady::now();
    while (!stop.stop_requested()) {
      for (auto& f : fds) f.revents = 0;
      ::poll(fds.data(), fds.size(), 5);
      for (std::size_t i = 0; i < aircraft_.size(); ++i) {
        if ((fds[i].revents & POLLIN) == 0) continue;
        Aircraft& a = *aircraft_[i];
        for (;;) {
          const auto r = a.socket.receive(buf);
          if (r.status != mr::IoStatus::done) break;
          const std::int64_t at = wall_ns();
          if (!a.peer) a.peer = r.from;
          a.parser.feed_datagram(std::span<const std::uint8_t>(buf.data(), r.size), [&](const mav::Frame& f) { handle(i, a, f, at); });
        }
      }
      const auto now = Steady::now();
      const bool hb = now >= next_hb, pos = now >= next_pos;
      if (hb) next_hb += 500ms;
      if (pos) next_pos += 100ms;
      for (auto& a : aircraft_) {
        if (!a->peer) continue;
        if (hb) {
          mav::Heartbeat h;
          h.type = mav::MavType::vtol_tiltrotor;
          h.autopilot = mav::MavAutopilot::px4;
          h.base_mode = static_cast<std::uint8_t>(mav::mode_flag::custom_mode_enabled | (a->armed ? mav::mode_flag::safety_armed : 0));
          h.custom_mode = a->mode;
          a->send(h);
        }
        if (pos) a->send(mav::LocalPositionNed{});
      }
    }
  }

  void handle(std::size_t i, Aircraft& a, const mav::Frame& f, std::int64_t at) {
    if (auto sp = mav::decode<mav::SetPositionTargetLocalNed>(f)) {
      const auto code = std::lround(sp->vy * 1000.0F);
      if (code >= 0) record(i, static_cast<std::uint32_t>(code), at);
    } else if (auto c = mav::decode<mav::CommandLong>(f)) {
      mav::CommandAck ack;
      ack.command = c->command;
      ack.target_system = f.sysid();
      ack.target_component = f.compid();
      if (auto m = mav::px4_mode_from_command(*c)) a.mode = mav::encode_px4_custom_mode(*m);
      if (c->command == mav::MavCmd::component_arm_disarm) a.armed = c->param1 == 1.0F;
      a.send(ack);
    }
  }

  const Published& published_;
  Window& window_;
  std::vector<std::unique_ptr<Aircraft>> aircraft_;
  std::jthread thread_;
};

struct Result {
  std::vector<double> latency_ms;
  std::vector<double> made_ms;  // --breakdown: twin stamp -> ControlSetpoint.stamp_ns (the gateway makes it)
  std::vector<double> rate_hz;  // per vehicle and round
  double max_gap_ms = 0.0;
  double cpu_s = 0.0;
  double window_s = 0.0;
  bool failed = false;
};


// One design over one window: a fresh child process and fresh aircraft sockets.
void measure(const std::string& design, std::size_t n, double seconds, int domain, const Published& published,
             const fs::path& dir, bus::Participant* breakdown, int priority, Result& result) {
  Window window;
  window.arrivals.resize(n);
  Fleet fleet(n, published, window, priority);
  std::vector<double> made_ms;
  std::optional<bus::Reader<msg::ControlSetpoint>> made;
  if (breakdown != nullptr && design != "bus") {
    made.emplace(*breakdown, bus::topics::control_setpoint, [&](const msg::ControlSetpoint& c, const bus::SampleMeta& m) {
      if (!m.valid_data) return;
      std::lock_guard lock(window.m);
      if (window.recording) made_ms.push_back(static_cast<double>(c.stamp_ns() - c.twin_stamp_ns()) * 1e-6);
    });
  }
  std::optional<vdt::testing::ChildProcess> child;
  const std::map<std::string, std::string> env{{"VDT_DOMAIN_ID", std::to_string(domain)}};
  const bool probe = design == "bus";
  if (probe) {
    fs::remove(dir / "ready");
    fs::remove(dir / "record");
    fs::remove(dir / "bus-arrivals.txt");
    child.emplace(fs::read_symlink("/proc/self/exe"), std::vector<std::string>{"--bus-probe", dir.string(), std::to_string(priority)}, env);
  } else {
    std::ofstream cfg(dir / "d2p.yaml");
    cfg << "d2p_gateway:\n  vehicles:\n";
    for (std::size_t i = 0; i < n; ++i)
      cfg << "    - vehicle_id: v" << i << "\n      aircraft: {address: 127.0.0.1, port: " << fleet.port(i) << "}\n";
    cfg << "  auto_engage: true\n  type_mask: velocity_yaw\n  require_twin_health: false\n  setpoint_trigger: " << design
        << "\n  realtime_priority: " << priority << "\n";
    cfg.close();
    child.emplace(vdt::testing::program_path("d2p-gateway"), std::vector<std::string>{"--config", (dir / "d2p.yaml").string()}, env);
  }
  const auto deadline = Steady::now() + 60s;
  auto ready = [&] { return probe ? fs::exists(dir / "ready") : fleet.armed() >= n; };
  while (!ready() && Steady::now() < deadline) std::this_thread::sleep_for(50ms);
  if (!ready()) {
    std::cerr << design << ": not ready within 60 s (" << fleet.armed() << " of " << n << " engaged)\n"
              << child->stderr_text();
    result.failed = true;
    return;
  }
  std::this_thread::sleep_for(500ms);
  const double cpu0 = process_cpu_s(child->pid());
  {
    std::lock_guard lock(window.m);
    window.recording = true;
  }
  if (probe) std::ofstream(dir / "record") << "record\n";
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  if (probe) fs::remove(dir / "record");
  {
    std::lock_guard lock(window.m);
    window.recording = false;
  }
  result.cpu_s += process_cpu_s(child->pid()) - cpu0;
  result.window_s += seconds;
  child->signal(SIGTERM);
  child->wait(10s);
  made.reset();
  std::lock_guard lock(window.m);
  result.made_ms.insert(result.made_ms.end(), made_ms.begin(), made_ms.end());
  if (probe) {
    std::ifstream in(dir / "bus-arrivals.txt");
    long vehicle = 0;
    std::int64_t at = 0, latency = 0;
    while (in >> vehicle >> at >> latency) {
      if (vehicle < 0 || static_cast<std::size_t>(vehicle) >= n) continue;
      window.latency_ms.push_back(static_cast<double>(latency) * 1e-6);
      window.arrivals[static_cast<std::size_t>(vehicle)].push_back(at);
    }
  }
  result.latency_ms.insert(result.latency_ms.end(), window.latency_ms.begin(), window.latency_ms.end());
  for (auto& a : window.arrivals) {
    result.rate_hz.push_back(static_cast<double>(a.size()) / seconds);
    std::sort(a.begin(), a.end());
    for (std::size_t k = 1; k < a.size(); ++k) result.max_gap_ms = std::max(result.max_gap_ms, static_cast<double>(a[k] - a[k - 1]) * 1e-6);
  }
}

void run_case(const std::vector<std::string>& designs, std::size_t n, double seconds, double twin_rate, int rounds,
              int domain, bool breakdown, int priority) {
  const fs::path dir = fs::temp_directory_path() / ("bench-d2p-" + std::to_string(::getpid()) + "-" + std::to_string(n));
  fs::create_directories(dir);
  Published published(n);
  for (auto& v : published) v = std::vector<std::atomic<std::int64_t>>(kCodes);

  bus::ParticipantOptions o;
  o.name = "bench-twin";
  o.domain_id = domain;
  bus::Participant participant(o);
  bus::Writer<msg::VehicleState> writer(participant, bus::topics::twin_state);
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < n; ++i) ids.push_back("v" + std::to_string(i));
  std::jthread twin([&](std::stop_token stop) {
    const std::string scheduling = vdt::app::enter_realtime(priority);
    std::printf("twin publisher, aircraft and gateway stream: %s\n", scheduling.c_str());
    auto next = Steady::now();
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / twin_rate));
    std::uint32_t seq = 0;
    msg::VehicleState s;
    s.source(msg::STATE_SOURCE_TWIN);
    msg::Quaternion q;
    q.w(1.0);
    s.attitude(q);
    while (!stop.stop_requested()) {
      next += period;
      std::this_thread::sleep_until(next);
      const std::uint32_t code = seq % kCodes;
      for (std::size_t i = 0; i < n; ++i) {
        s.vehicle_id(ids[i]);
        s.sequence_number(seq);
        msg::Vector3 v;
        v.y(code * 1e-3);
        s.velocity_ned_mps(v);
        const std::int64_t stamp = wall_ns();
        s.stamp_ns(stamp);
        published[i][code] = stamp;
        writer.write(s);
      }
      ++seq;
    }
  });

  std::map<std::string, Result> results;
  for (int r = 0; r < rounds; ++r)
    for (const auto& d : designs) measure(d, n, seconds, domain, published, dir, breakdown ? &participant : nullptr, priority, results[d]);
  twin.request_stop();
  twin.join();
  fs::remove_all(dir);

  std::printf("\n%zu vehicle(s), twin at %.0f Hz, %d round(s) of %.0f s per design\n", n, twin_rate, rounds, seconds);
  std::printf("%-46s", "");
  for (const auto& d : designs) std::printf(" %12s", d.c_str());
  std::printf("\n");
  auto row = [&](const char* name, const char* fmt, auto value) {
    std::printf("%-46s", name);
    for (const auto& d : designs) {
      const Result& res = results[d];
      if (res.failed || res.latency_ms.empty()) {
        std::printf(" %12s", "failed");
      } else {
        std::printf(fmt, value(res));
      }
    }
    std::printf("\n");
  };
  const Result& base = results["bus"];
  row("twin stamp -> datagram p50 [ms]", " %12.3f", [](const Result& r) { return percentile(r.latency_ms, 0.50); });
  row("twin stamp -> datagram p99 [ms]", " %12.3f", [](const Result& r) { return percentile(r.latency_ms, 0.99); });
  row("twin stamp -> datagram max [ms]", " %12.3f", [](const Result& r) { return percentile(r.latency_ms, 1.0); });
  row("p50 / bus p50", " %12.2f", [&](const Result& r) { return percentile(r.latency_ms, 0.5) / percentile(base.latency_ms, 0.5); });
  row("p99 / bus p99", " %12.2f", [&](const Result& r) { return percentile(r.latency_ms, 0.99) / percentile(base.latency_ms, 0.99); });
  if (breakdown) {
    auto made_row = [&](const char* name, double p) {
      std::printf("%-46s", name);
      for (const auto& d : designs) {
        const Result& res = results[d];
        if (res.made_ms.empty()) {
          std::printf(" %12s", "-");
        } else {
          std::printf(" %12.3f", percentile(res.made_ms, p));
        }
      }
      std::printf("\n");
    };
    made_row("  of which twin stamp -> gateway sends, p50", 0.5);
    made_row("  of which twin stamp -> gateway sends, p99", 0.99);
  }
  row("datagrams per vehicle, mean [Hz]", " %12.2f", [](const Result& r) {
    double s = 0.0;
    for (double x : r.rate_hz) s += x;
    return s / static_cast<double>(r.rate_hz.size());
  });
  row("datagrams per vehicle, slowest vehicle [Hz]", " %12.2f",
      [](const Result& r) { return *std::min_element(r.rate_hz.begin(), r.rate_hz.end()); });
  row("longest gap of a vehicle [ms]", " %12.1f", [](const Result& r) { return r.max_gap_ms; });
  row("CPU per vehicle [% of one core]", " %12.3f",
      [&](const Result& r) { return r.cpu_s / r.window_s / static_cast<double>(n) * 100.0; });
  std::printf("(bus: every twin sample at a bus reader, the floor; timer / twin_arrival: the d2p-gateway's 30 Hz\n"
              " setpoints at the aircraft)\n");
}

}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("VDT_DOMAIN_ID");
  const int domain = env ? std::atoi(env) : 91;
  if (argc == 4 && std::strcmp(argv[1], "--bus-probe") == 0) {
    return run_bus_probe(argv[2], domain, std::atoi(argv[3]));
  }
  std::vector<std::size_t> fleets{1, 100};
  double seconds = 10.0, twin_rate = 100.0;
  int rounds = 1;
  int priority = 0;
  bool breakdown = false;
  std::vector<std::string> designs{"bus", "timer", "twin_arrival"};
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--breakdown") {
      breakdown = true;
      --i;  // a flag without a value
    } else if (i + 1 >= argc) {
      std::cerr << a << ": needs a value\n";
      return 2;
    } else if (a == "--vehicles") {
      fleets.clear();
      std::stringstream s(argv[i + 1]);
      for (std::string x; std::getline(s, x, ',');) fleets.push_back(std::stoul(x));
    } else if (a == "--seconds") {
      seconds = std::stod(argv[i + 1]);
    } else if (a == "--twin-rate") {
      twin_rate = std::stod(argv[i + 1]);
    } else if (a == "--designs") {
      designs.clear();
      std::stringstream s(argv[i + 1]);
      for (std::string x; std::getline(s, x, ',');) {
        if (x != "bus" && x != "timer" && x != "twin_arrival") {
          std::cerr << "--designs: " << x << " is not one of bus, timer, twin_arrival\n";
          return 2;
        }
        designs.push_back(x);
      }
      if (std::find(designs.begin(), designs.end(), "bus") == designs.end()) {
        std::cerr << "--designs: bus (the baseline) must be one of them\n";
        return 2;
      }
    } else if (a == "--realtime-priority") {
      priority = std::clamp(std::atoi(argv[i + 1]), 0, 99);
    } else if (a == "--rounds") {
      rounds = std::max(1, std::atoi(argv[i + 1]));
    } else {
      std::cerr << "usage: bench_d2p_gateway [--vehicles 1,100] [--seconds 10] [--twin-rate 100] [--rounds 1]\n"
                   "                         [--designs bus,timer,twin_arrival] [--breakdown] [--realtime-priority P]\n";
      return 2;
    }
  }
  std::printf("d2p-gateway benchmark: twin stamp -> setpoint datagram at the aircraft, timer vs twin_arrival trigger;\n"
              "baseline: the bus latency alone (twin stamp -> a bus reader in another process), same run\n");
  for (std::size_t n : fleets) run_case(designs, n, seconds, twin_rate, rounds, domain, breakdown, priority);
  return 0;
}
