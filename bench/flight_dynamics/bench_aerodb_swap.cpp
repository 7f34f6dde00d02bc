// The 100 Hz state grid of flight-dynamics across live AeroDB swaps: aerodb-service offers two databases, the
// twin (real time, on the ground) is switched between them once a second by AeroDbSelection, and, in a third
// phase, one database file is rewritten once every two seconds, so that a new version crosses the bus and is
// parsed and verified beside the running twin before the swap. Figure: the largest interval between
// consecutive VehicleState stamps (the twin's own publish clock) and the count of intervals longer than two
// periods (a step late by more than one period), per phase; the baseline is the phase without swaps, same run.
//   bench_aerodb_swap [seconds per phase, default 10]
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>
#include <vector>

#include "vdt/aero/aerodb_io.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/bus/writer.hpp"

extern char** environ;
namespace fs = std::filesystem;

namespace {

pid_t spawn(const std::string& program, const std::string& config, int domain) {
  const std::string d = std::to_string(domain);
  std::vector<char*> argv{const_cast<char*>(program.c_str()), const_cast<char*>("--config"), const_cast<char*>(config.c_str()),
                          const_cast<char*>("--domain"), const_cast<char*>(d.c_str()), const_cast<char*>("--log-level"),
                          const_cast<char*>("warn"), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

struct Phase {
  double max_gap_ms = 0;
  int late = 0, samples = 0;
};

Phase measure(const std::vector<int64_t>& stamps) {
  Phase p;
  p.samples = static_cast<int>(stamps.size());
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    const double gap = static_cast<double>(stamps[i] - stamps[i - 1]) * 1e-6;
    p.max_gap_ms = std::max(p.max_gap_ms, gap);
    if (gap > 20.0) ++p.late;
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::max(2.0, std::atof(argv[1])) : 10.0;
  const int domain = std::getenv("VDT_DOMAIN_ID") ? std::atoi(std::getenv("VDT_DOMAIN_ID")) : 93;
  const fs::path dir = fs::temp_directory_path() / ("bench_aerodb_swap_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto handbook = vdt::aero::read_aerodb(std::string(VDT_BINARY_DIR) + "/data/kp2_aerodb.json");
  auto write_copy = [&](const std::string& id, const std::string& version, const fs::path& file) {
    std::vector<vdt::aero::Table> tables(handbook.tables().begin(), handbook.tables().end());
    vdt::aero::write_aerodb(vdt::aero::AeroDb({id, version, "bench copy"}, handbook.reference(), std::move(tables)), file);
  };
  write_copy("kp2-a", "1", dir / "a.json");
  write_copy("kp2-b", "1", dir / "b.json");
  std::ofstream(dir / "aerodb.yaml") << "aerodb:\n  databases:\n    - {path: a.json, active: true}\n    - {path: b.json}\n"
                                        "  rescan_period_s: 0.2\n";
  std::ofstream(dir / "fd.yaml") << "flight_dynamics:\n  gains: " << VDT_SOURCE_DIR
                                 << "/config/control/kp2_gains.yaml\n  vehicles:\n    - id: kp2-bench\n";

  vdt::bus::ParticipantOptions o;
  o.name = "bench-observer";
  o.domain_id = domain;
  vdt::bus::Participant bus(o);
  std::mutex m;
  std::vector<int64_t> stamps;
  vdt::bus::Reader<vdt::msg::VehicleState> reader(bus, vdt::bus::topics::twin_state,
                                                  [&](const vdt::msg::VehicleState& s, const vdt::bus::SampleMeta& meta) {
                                                    if (!meta.valid_data) return;
                                                    std::lock_guard lock(m);
                                                    stamps.push_back(s.stamp_ns());
                                                  });
  vdt::bus::Writer<vdt::msg::AeroDbSelection> select(bus, vdt::bus::topics::aerodb_selection);
  const pid_t aerodb = spawn(std::string(VDT_BINARY_DIR) + "/bin/aerodb-service", (dir / "aerodb.yaml").string(), domain);
  const pid_t fd = spawn(std::string(VDT_BINARY_DIR) + "/bin/flight-dynamics", (dir / "fd.yaml").string(), domain);
  for (int i = 0; i < 300; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::lock_guard lock(m);
    if (stamps.size() > 200) break;
  }
  select.wait_for_readers(1, std::chrono::seconds(10));
  auto take = [&] {
    std::lock_guard lock(m);
    auto out = std::move(stamps);
    stamps.clear();
    return out;
  };
  take();
  const auto step = std::chrono::milliseconds(100);
  const int ticks = static_cast<int>(seconds * 10);
  for (int i = 0; i < ticks; ++i) std::this_thread::sleep_for(step);
  const Phase quiet = measure(take());
  uint32_t sequence = 0;
  int swaps = 0;
  for (int i = 0; i < ticks; ++i) {
    if (i % 10 == 0) {
      vdt::msg::AeroDbSelection s;
      s.vehicle_id("*");
      s.operator_id("bench");
      s.sequence_number(++sequence);
      s.db_id(swaps % 2 == 0 ? "kp2-b" : "kp2-a");
      select.write(s);
      ++swaps;
    }
    std::this_thread::sleep_for(step);
  }
  const Phase selected = measure(take());
  // Back on kp2-a, then new versions of it: each crosses the bus (3.4 MB) and is verified beside the twin.
  vdt::msg::AeroDbSelection back;
  back.vehicle_id("*");
  back.sequence_number(++sequence);
  back.db_id("kp2-a");
  select.write(back);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  take();
  int updates = 0;
  for (int i = 0; i < ticks; ++i) {
    if (i % 20 == 0) {
      write_copy("kp2-a", std::to_string(2 + updates), dir / "a.json.new");
      fs::rename(dir / "a.json.new", dir / "a.json");
      ++updates;
    }
    std::this_thread::sleep_for(step);
  }
  const Phase updated = measure(take());
  kill(fd, SIGTERM);
  kill(aerodb, SIGTERM);
  waitpid(fd, nullptr, 0);
  waitpid(aerodb, nullptr, 0);
  fs::remove_all(dir);
  std::printf("| phase (%.0f s each, 100 Hz state grid) | samples | largest interval (ms) | intervals > 20 ms |\n|---|---|---|---|\n", seconds);
  std::printf("| baseline: no swap | %d | %.2f | %d |\n", quiet.samples, quiet.max_gap_ms, quiet.late);
  std::printf("| a selection swap every 1 s (%d swaps) | %d | %.2f | %d |\n", swaps, selected.samples, selected.max_gap_ms, selected.late);
  std::printf("| a new version every 2 s over the bus, verified and swapped (%d) | %d | %.2f | %d |\n", updates, updated.samples,
              updated.max_gap_ms, updated.late);
  std::printf("ratio of largest intervals, swaps / baseline: %.2f (selection), %.2f (new versions)\n",
              selected.max_gap_ms / quiet.max_gap_ms, updated.max_gap_ms / quiet.max_gap_ms);
  return 0;
}
