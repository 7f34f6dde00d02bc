// Jitter of flight-dynamics' 100 Hz VehicleState in real-time mode: the deviation of each sample's arrival
// interval from the 10 ms period (p50, p99, max), measured at a reader in this process, beside the same
// statistics of a plain sleep_until 100 Hz loop in this process measured in the same run (the floor the
// machine's scheduler sets). The twin runs as a real process on the bus.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vdt/bus/reader.hpp"

extern char** environ;

namespace {
using Clock = std::chrono::steady_clock;

struct Stats {
  double p50, p99, max;
};

Stats deviation_stats(const std::vector<Clock::time_point>& t, double period_s) {
  std::vector<double> d;
  for (size_t i = 1; i < t.size(); ++i)
    d.push_back(std::abs(std::chrono::duration<double>(t[i] - t[i - 1]).count() - period_s) * 1e3);
  std::sort(d.begin(), d.end());
  auto at = [&](double p) { return d[static_cast<size_t>(p * static_cast<double>(d.size() - 1))]; };
  return {at(0.5), at(0.99), d.back()};
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::max(2.0, std::atof(argv[1])) : 10.0;
  const int domain = std::getenv("VDT_DOMAIN_ID") ? std::atoi(std::getenv("VDT_DOMAIN_ID")) : 92;
  const std::string bin = std::string(VDT_BINARY_DIR) + "/bin/flight-dynamics";
  const std::string cfg = std::string(VDT_BINARY_DIR) + "/bench_state_jitter.yaml";
  std::ofstream(cfg) << "flight_dynamics:\n  aerodb_file: " << VDT_BINARY_DIR << "/data/kp2_aerodb.json\n  gains: "
                     << VDT_SOURCE_DIR << "/config/control/kp2_gains.yaml\n  vehicles:\n    - id: kp2-bench\n";

  // Baseline: a plain 100 Hz loop on the steady clock.
  std::vector<Clock::time_point> baseline;
  {
    auto next = Clock::now();
    const auto end = next + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    while (next < end) {
      next += std::chrono::milliseconds(10);
      std::this_thread::sleep_until(next);
      baseline.push_back(Clock::now());
    }
  }

  std::string dom = "VDT_DOMAIN_ID=" + std::to_string(domain);
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "VDT_DOMAIN_ID=", 14) != 0) envp.push_back(*e);
  envp.push_back(dom.data());
  envp.push_back(nullptr);
  std::string a0 = bin, a1 = "--config", a2 = cfg, a3 = "--log-level", a4 = "warn";
  char* child_argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), a4.data(), nullptr};
  pid_t child = -1;
  if (posix_spawn(&child, bin.c_str(), nullptr, nullptr, child_argv, envp.data()) != 0) {
    std::perror("posix_spawn flight-dynamics");
    return 1;
  }

  std::mutex m;
  std::vector<Clock::time_point> arrivals;
  bool recording = false;
  {
    vdt::bus::ParticipantOptions o;
    o.name = "bench-jitter";
    o.domain_id = domain;
    vdt::bus::Participant p(o);
    vdt::bus::Reader<vdt::msg::VehicleState> reader(p, vdt::bus::topics::twin_state,
                                                    [&](const vdt::msg::VehicleState&, const vdt::bus::SampleMeta& meta) {
                                                      if (!meta.valid_data) return;
                                                      std::lock_guard lock(m);
                                                      if (recording) arrivals.push_back(Clock::now());
                                                    });
    reader.wait_for_writers(1, std::chrono::seconds(30));
    std::this_thread::sleep_for(std::chrono::seconds(2));  // past start-up
    { std::lock_guard lock(m); recording = true; }
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    { std::lock_guard lock(m); recording = false; }
  }
  kill(child, SIGTERM);
  int status = 0;
  waitpid(child, &status, 0);
  if (arrivals.size() < 10) {
    std::fprintf(stderr, "bench_state_jitter: only %zu samples arrived\n", arrivals.size());
    return 1;
  }
  const auto b = deviation_stats(baseline, 0.01), t = deviation_stats(arrivals, 0.01);
  const double rate = static_cast<double>(arrivals.size() - 1) /
                      std::chrono::duration<double>(arrivals.back() - arrivals.front()).count();
  std::printf("flight-dynamics real-time VehicleState, %.0f s, %zu samples, %.2f Hz\n", seconds, arrivals.size(), rate);
  std::printf("  %-34s |dev| from 10 ms: p50 %6.3f ms  p99 %6.3f ms  max %6.3f ms\n", "plain sleep_until loop (baseline)",
              b.p50, b.p99, b.max);
  std::printf("  %-34s |dev| from 10 ms: p50 %6.3f ms  p99 %6.3f ms  max %6.3f ms\n", "twin state at a bus reader", t.p50,
              t.p99, t.max);
  std::printf("  ratio twin/baseline              p50 %6.2f     p99 %6.2f\n", t.p50 / std::max(b.p50, 1e-6),
              t.p99 / std::max(b.p99, 1e-6));
  return 0;
}
