// d2p-gateway benchmark: the real process with N vehicles (default 1 and 100) against N scripted aircraft on
// loopback UDP, the bench publishing each twin at 100 Hz on the bus. Measured per case, over a window once
// every aircraft is engaged:
//   - latency from a twin state's publication to the setpoint made from it arriving at the aircraft (p50/p99);
//     the twin's sample number rides in vy (velocity + yaw mask) so each datagram names its twin state;
//   - jitter of the 30 Hz stream at the aircraft: p99 of |inter-arrival - period|;
//   - gateway CPU per vehicle (utime + stime of the process over the window, /proc/<pid>/stat; getrusage of
//     the baseline thread).
// Baseline in the same run: an in-process 30 Hz sleep_until loop that samples the newest twin publication
// directly (no DDS, no gateway) and sends one datagram per vehicle straight to a UDP receiver. Ratios are
// gateway / baseline.
//
//   build/bench/bench_d2p_gateway [--vehicles 1,100] [--seconds 10] [--twin-rate 100]
#include <poll.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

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

constexpr int kCodes = 1000;  // twin sample numbers modulo this ride in vy as code * 1 mm/s
constexpr auto kPeriod = std::chrono::nanoseconds(33'333'333);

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
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  double ut = 0, st = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) ut = std::stod(field);
    if (i == 15) st = std::stod(field);
  }
  return (ut + st) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double thread_cpu_s() {
  rusage u{};
  ::getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

struct Samples {
  std::mutex m;
  std::vector<double> latency_ms, jitter_ms, base_latency_ms, base_jitter_ms;
  bool recording = false;
};

// N scripted aircraft (ACCEPTED to everything, HEARTBEAT 2 Hz, LOCAL_POSITION_NED 10 Hz) plus the baseline's
// receiver, all served by one thread.
class Fleet {
 public:
  Fleet(std::size_t n, const std::vector<std::vector<std::atomic<std::int64_t>>>& published, Samples& samples)
      : published_(published), samples_(samples), baseline_rx_(mr::loopback(0)) {
    for (std::size_t i = 0; i < n; ++i) aircraft_.push_back(std::make_unique<Aircraft>());
    thread_ = std::jthread([this](std::stop_token s) { loop(s); });
  }
  std::uint16_t port(std::size_t i) const { return aircraft_[i]->socket.local_address().port; }
  mr::Ipv4Address baseline_address() const { return baseline_rx_.local_address(); }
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
    std::int64_t last_arrival = 0;
    template <class M>
    void send(const M& m) {
      const auto f = sender.encode(m);
      (void)socket.send_to(f.bytes(), *peer);
    }
  };

  void loop(std::stop_token stop) {
    std::vector<pollfd> fds;
    for (const auto& a : aircraft_) fds.push_back({a->socket.fd(), POLLIN, 0});
    fds.push_back({baseline_rx_.fd(), POLLIN, 0});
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
      if (fds.back().revents & POLLIN) {
        for (;;) {
          const auto r = baseline_rx_.receive(buf);
          if (r.status != mr::IoStatus::done || r.size < 12) break;
          const std::int64_t at = wall_ns();
          std::uint32_t vehicle = 0, code = 0;
          std::memcpy(&vehicle, buf.data(), 4);
          std::memcpy(&code, buf.data() + 4, 4);
          const std::int64_t pub = published_[vehicle][code].load();
          std::lock_guard lock(samples_.m);
          if (samples_.recording && pub > 0) samples_.base_latency_ms.push_back(static_cast<double>(at - pub) * 1e-6);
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
      const auto code = static_cast<int>(std::lround(sp->vy * 1000.0F));
      if (code < 0 || code >= kCodes) return;
      const std::int64_t pub = published_[i][static_cast<std::size_t>(code)].load();
      std::lock_guard lock(samples_.m);
      if (samples_.recording) {
        if (pub > 0) samples_.latency_ms.push_back(static_cast<double>(at - pub) * 1e-6);
        if (a.last_arrival > 0) samples_.jitter_ms.push_back(std::abs(static_cast<double>(at - a.last_arrival - kPeriod.count())) * 1e-6);
      }
      a.last_arrival = at;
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

  const std::vector<std::vector<std::atomic<std::int64_t>>>& published_;
  Samples& samples_;
  std::vector<std::unique_ptr<Aircraft>> aircraft_;
  mr::UdpSocket baseline_rx_;
  std::jthread thread_;
};

void run_case(std::size_t n, double seconds, double twin_rate, int domain) {
  const fs::path dir = fs::temp_directory_path() / ("bench-d2p-" + std::to_string(::getpid()) + "-" + std::to_string(n));
  fs::create_directories(dir);
  std::vector<std::vector<std::atomic<std::int64_t>>> published(n);
  for (auto& v : published) v = std::vector<std::atomic<std::int64_t>>(kCodes);
  std::vector<std::atomic<std::uint32_t>> newest(n);
  Samples samples;
  Fleet fleet(n, published, samples);
  {
    std::ofstream cfg(dir / "d2p.yaml");
    cfg << "d2p_gateway:\n  vehicles:\n";
    for (std::size_t i = 0; i < n; ++i)
      cfg << "    - vehicle_id: v" << i << "\n      aircraft: {address: 127.0.0.1, port: " << fleet.port(i) << "}\n";
    cfg << "  auto_engage: true\n  type_mask: velocity_yaw\n  require_twin_health: false\n";
  }
  bus::ParticipantOptions o;
  o.name = "bench-twin";
  o.domain_id = domain;
  bus::Participant participant(o);
  bus::Writer<msg::VehicleState> writer(participant, bus::topics::twin_state);

  std::jthread twin([&](std::stop_token stop) {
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
      const auto code = seq % kCodes;
      for (std::size_t i = 0; i < n; ++i) {
        s.vehicle_id("v" + std::to_string(i));
        s.sequence_number(seq);
        msg::Vector3 v;
        v.y(code * 1e-3);
        s.velocity_ned_mps(v);
        const std::int64_t stamp = wall_ns();
        s.stamp_ns(stamp);
        published[i][code] = stamp;
        writer.write(s);
        newest[i] = code;
      }
      ++seq;
    }
  });

  // The baseline: the same 30 Hz sampling of the newest twin state, sent straight to UDP.
  std::atomic<double> baseline_cpu{0.0};
  std::atomic<bool> measure_cpu{false};
  std::jthread baseline([&](std::stop_token stop) {
    mr::UdpSocket tx(mr::loopback(0));
    auto next = Steady::now();
    auto last = next;
    double cpu0 = 0.0;
    bool measuring = false;
    while (!stop.stop_requested()) {
      next += kPeriod;
      std::this_thread::sleep_until(next);
      const auto woke = Steady::now();
      {
        std::lock_guard lock(samples.m);
        if (samples.recording) samples.base_jitter_ms.push_back(std::abs(std::chrono::duration<double, std::milli>(woke - last - kPeriod).count()));
      }
      last = woke;
      for (std::uint32_t i = 0; i < n; ++i) {
        std::array<std::uint8_t, 65> datagram{};  // the size of a SET_POSITION_TARGET_LOCAL_NED frame
        const std::uint32_t code = newest[i];
        std::memcpy(datagram.data(), &i, 4);
        std::memcpy(datagram.data() + 4, &code, 4);
        (void)tx.send_to(datagram, fleet.baseline_address());
      }
      if (measure_cpu && !measuring) {
        measuring = true;
        cpu0 = thread_cpu_s();
      } else if (!measure_cpu && measuring) {
        measuring = false;
        baseline_cpu = thread_cpu_s() - cpu0;
      }
    }
  });

  vdt::testing::ChildProcess gateway(vdt::testing::program_path("d2p-gateway"), {"--config", (dir / "d2p.yaml").string()},
                                     {{"VDT_DOMAIN_ID", std::to_string(domain)}});
  const auto deadline = Steady::now() + 60s;
  while (fleet.armed() < n && Steady::now() < deadline) std::this_thread::sleep_for(50ms);
  if (fleet.armed() < n) {
    std::cerr << "only " << fleet.armed() << " of " << n << " aircraft engaged\n" << gateway.stderr_text();
    return;
  }
  std::this_thread::sleep_for(500ms);
  const double cpu0 = process_cpu_s(gateway.pid());
  {
    std::lock_guard lock(samples.m);
    samples.recording = true;
  }
  measure_cpu = true;
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const double gateway_cpu = process_cpu_s(gateway.pid()) - cpu0;
  measure_cpu = false;
  {
    std::lock_guard lock(samples.m);
    samples.recording = false;
  }
  std::this_thread::sleep_for(100ms);
  gateway.signal(SIGTERM);
  gateway.wait(10s);
  baseline.request_stop();
  baseline.join();
  twin.request_stop();
  twin.join();

  std::lock_guard lock(samples.m);
  const double l50 = percentile(samples.latency_ms, 0.5), l99 = percentile(samples.latency_ms, 0.99);
  const double b50 = percentile(samples.base_latency_ms, 0.5), b99 = percentile(samples.base_latency_ms, 0.99);
  const double j99 = percentile(samples.jitter_ms, 0.99), bj99 = percentile(samples.base_jitter_ms, 0.99);
  const double rate = static_cast<double>(samples.latency_ms.size()) / seconds / static_cast<double>(n);
  std::printf("\n%zu vehicle(s), twin at %.0f Hz, %.0f s window, %zu setpoints (%.2f Hz per vehicle)\n", n, twin_rate,
              seconds, samples.latency_ms.size(), rate);
  std::printf("%-44s %10s %10s %10s\n", "", "gateway", "baseline", "ratio");
  std::printf("%-44s %10.2f %10.2f %10.2f\n", "twin publication -> aircraft, p50 [ms]", l50, b50, l50 / b50);
  std::printf("%-44s %10.2f %10.2f %10.2f\n", "twin publication -> aircraft, p99 [ms]", l99, b99, l99 / b99);
  std::printf("%-44s %10.3f %10.3f %10.2f\n", "30 Hz jitter, p99 |dt - period| [ms]", j99, bj99, j99 / bj99);
  const double cpu_gw = gateway_cpu / seconds / static_cast<double>(n) * 100.0;
  const double cpu_base = baseline_cpu.load() / seconds / static_cast<double>(n) * 100.0;
  std::printf("%-44s %10.3f %10.3f %10.2f\n", "CPU per vehicle [% of one core]", cpu_gw, cpu_base, cpu_gw / cpu_base);
  fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::size_t> fleets{1, 100};
  double seconds = 10.0, twin_rate = 100.0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--vehicles") {
      fleets.clear();
      std::stringstream s(argv[i + 1]);
      for (std::string x; std::getline(s, x, ',');) fleets.push_back(std::stoul(x));
    } else if (a == "--seconds") {
      seconds = std::stod(argv[i + 1]);
    } else if (a == "--twin-rate") {
      twin_rate = std::stod(argv[i + 1]);
    } else {
      std::cerr << "usage: bench_d2p_gateway [--vehicles 1,100] [--seconds 10] [--twin-rate 100]\n";
      return 2;
    }
  }
  const char* env = std::getenv("VDT_DOMAIN_ID");
  const int domain = env ? std::atoi(env) : 91;
  std::printf("d2p-gateway benchmark (baseline: in-process 30 Hz sleep_until sampler sending straight to UDP)\n");
  for (std::size_t n : fleets) run_case(n, seconds, twin_rate, domain);
  return 0;
}
