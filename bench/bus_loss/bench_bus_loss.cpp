// Reliable delivery under loss, with the bus's writer QoS (heartbeat every 100 ms, services/bus/src/qos.cpp)
// against the same writer with Fast DDS's default 3 s heartbeat, in one run. A writer publishes 20 commands/s
// (kCommandQos: reliable, keep-last 32) for 10 s to a reader in another process; both run inside a network
// namespace this program makes (its own loopback; iptables drops each UDP packet with probability P, in
// both directions since every loopback packet passes INPUT once) and removes, also on failure. Printed per
// configuration: delivered / sent within the run, and the delay of each delivered command (send to receipt)
// at p50 / p99 / max. Needs root (ip netns, iptables); no traffic leaves the namespace.
//   bench_bus_loss [--loss 0.2] [--seconds 10] [--rounds 2]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"

extern char** environ;

namespace {
namespace bus = vdt::bus;
namespace msg = vdt::msg;
namespace dds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr const char* kNetns = "vdtqloss";
constexpr bus::Topic<msg::VehicleState> kTopic{"vdt/bench/loss", bus::kCommandQos, ""};

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// The namespace with its loopback up and the loss rule; removed when this goes out of scope.
class LossyNamespace {
 public:
  explicit LossyNamespace(double loss) {
    sh(std::string("ip netns del ") + kNetns);  // a leftover of an interrupted run
    if (sh(std::string("ip netns add ") + kNetns) != 0) throw std::runtime_error("ip netns add failed (root needed)");
    sh(std::string("ip netns exec ") + kNetns + " ip link set lo up");
    if (loss > 0 && sh(std::string("ip netns exec ") + kNetns + " iptables -A INPUT -p udp -m statistic --mode random --probability " +
                       std::to_string(loss) + " -j DROP") != 0) {
      sh(std::string("ip netns del ") + kNetns);
      throw std::runtime_error("iptables statistic rule failed");
    }
  }
  ~LossyNamespace() { sh(std::string("ip netns del ") + kNetns); }
  LossyNamespace(const LossyNamespace&) = delete;
  LossyNamespace& operator=(const LossyNamespace&) = delete;
};

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot spawn " + args[0]);
  return pid;
}

int reap(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bus::ParticipantOptions options(const std::string& name, int domain) {
  bus::ParticipantOptions o;
  o.name = name;
  o.domain_id = domain;
  return o;
}

// The writer: the bus's writer QoS for kCommandQos, optionally with Fast DDS's default heartbeat put back.
int run_writer(int domain, bool default_heartbeat, double seconds) {
  bus::Participant p(options("bench-loss-writer", domain));
  dds::DataWriterQos qos = bus::writer_qos(kTopic.qos, true);
  if (default_heartbeat) qos.reliable_writer_qos().times.heartbeatPeriod = dds::DATAWRITER_QOS_DEFAULT.reliable_writer_qos().times.heartbeatPeriod;
  dds::DataWriter* w = p.publisher().create_datawriter(&p.topic<msg::VehicleState>(kTopic.name), qos);
  if (w == nullptr) return 2;
  // Matched once the reader's discovery got through the loss.
  const auto deadline = Clock::now() + 30s;
  dds::PublicationMatchedStatus st{};
  while (Clock::now() < deadline && (w->get_publication_matched_status(st), st.current_count) < 1) std::this_thread::sleep_for(20ms);
  if (st.current_count < 1) return 3;
  std::this_thread::sleep_for(500ms);
  msg::VehicleState s;
  s.vehicle_id("kp2-1");
  const int n = static_cast<int>(seconds * 20);
  auto next = Clock::now();
  for (int i = 0; i < n; ++i) {
    s.sequence_number(static_cast<std::uint32_t>(i));
    s.stamp_ns(wall_ns());
    w->write(&s);
    next += 50ms;
    std::this_thread::sleep_until(next);
  }
  std::printf("sent %d\n", n);
  std::fflush(stdout);
  std::this_thread::sleep_for(4s);  // time for the last repairs (longer than one default heartbeat)
  p.publisher().delete_datawriter(w);
  return 0;
}

int run_reader(int domain, double seconds) {
  bus::Participant p(options("bench-loss-reader", domain));
  std::mutex m;
  std::vector<double> delays_ms;
  bus::Reader<msg::VehicleState> r(p, kTopic, [&](const msg::VehicleState& s, const bus::SampleMeta& meta) {
    if (!meta.valid_data) return;
    std::lock_guard lock(m);
    delays_ms.push_back(static_cast<double>(wall_ns() - s.stamp_ns()) * 1e-6);
  });
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds + 12.0));
  std::lock_guard lock(m);
  for (double d : delays_ms) std::printf("%.3f\n", d);
  return 0;
}

struct Outcome {
  int sent = 0;
  std::vector<double> delays_ms;
};

Outcome round(const std::string& self, int domain, bool default_heartbeat, double seconds, const fs::path& dir) {
  const fs::path rlog = dir / "reader.out", wlog = dir / "writer.out";
  const pid_t reader = spawn({"ip", "netns", "exec", kNetns, self, "--reader", "--domain", std::to_string(domain),
                              "--seconds", std::to_string(seconds)}, rlog);
  const pid_t writer = spawn({"ip", "netns", "exec", kNetns, self, "--writer", "--domain", std::to_string(domain),
                              "--seconds", std::to_string(seconds), default_heartbeat ? "--default-heartbeat" : "--tuned"},
                             wlog);
  const int wrc = reap(writer);
  const int rrc = reap(reader);
  Outcome o;
  std::ifstream w(wlog);
  std::string word;
  if (w >> word >> o.sent; wrc != 0 || rrc != 0) std::fprintf(stderr, "writer exit %d, reader exit %d\n", wrc, rrc);
  std::ifstream r(rlog);
  for (double d; r >> d;) o.delays_ms.push_back(d);
  return o;
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  double loss = 0.2, seconds = 10;
  int rounds = 2, domain = 200;
  std::string role;
  bool default_heartbeat = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--loss") loss = std::stod(next());
    else if (a == "--seconds") seconds = std::stod(next());
    else if (a == "--rounds") rounds = std::stoi(next());
    else if (a == "--domain") domain = std::stoi(next());
    else if (a == "--reader" || a == "--writer") role = a;
    else if (a == "--default-heartbeat") default_heartbeat = true;
    else if (a == "--tuned") default_heartbeat = false;
    else {
      std::fprintf(stderr, "usage: bench_bus_loss [--loss P] [--seconds S] [--rounds N]\n");
      return 64;
    }
  }
  if (role == "--writer") return run_writer(domain, default_heartbeat, seconds);
  if (role == "--reader") return run_reader(domain, seconds);
  if (::geteuid() != 0) {
    std::fprintf(stderr, "bench_bus_loss needs root (ip netns, iptables)\n");
    return 77;
  }
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const fs::path dir = fs::path(VDT_BINARY_DIR) / "bench-bus-loss";
  fs::create_directories(dir);
  std::printf("reliable commands at 20 Hz for %.0f s, keep-last 32, %.0f %% UDP loss each way, %d rounds alternating\n",
              seconds, loss * 100, rounds);
  Outcome totals[2];
  try {
    LossyNamespace ns(loss);
    for (int r = 0; r < rounds; ++r) {
      for (int c = 0; c < 2; ++c) {  // c = 0: Fast DDS default heartbeat (baseline); 1: the bus's
        const Outcome o = round(self, domain, c == 0, seconds, dir);
        totals[c].sent += o.sent;
        totals[c].delays_ms.insert(totals[c].delays_ms.end(), o.delays_ms.begin(), o.delays_ms.end());
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_bus_loss: %s\n", e.what());
    return 1;
  }
  const char* names[2] = {"Fast DDS default heartbeat 3 s (baseline)", "bus QoS, heartbeat 100 ms"};
  std::printf("| writer | delivered | p50 delay | p99 delay | max delay |\n|---|---|---|---|---|\n");
  for (int c = 0; c < 2; ++c) {
    const auto& t = totals[c];
    std::printf("| %s | %zu of %d (%.1f %%) | %.1f ms | %.1f ms | %.1f ms |\n", names[c], t.delays_ms.size(), t.sent,
                t.sent ? 100.0 * static_cast<double>(t.delays_ms.size()) / t.sent : 0.0, pct(t.delays_ms, 0.5),
                pct(t.delays_ms, 0.99), pct(t.delays_ms, 1.0));
  }
  const double base99 = pct(totals[0].delays_ms, 0.99), tuned99 = pct(totals[1].delays_ms, 0.99);
  if (tuned99 > 0) std::printf("p99 delay ratio baseline / tuned: %.1f\n", base99 / tuned99);
  return 0;
}
