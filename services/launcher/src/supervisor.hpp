// Runs one host's services: starts them in dependency order, each gated on its own ServiceHealth saying
// RUNNING (same pid), restarts a crashed one with exponential backoff and says so on vdt/system/event, and
// stops them in reverse order (each with its own stop signal, SIGKILL after its timeout).
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "launch_file.hpp"
#include "vdt/faults/process.hpp"
#include "vdt/runtime/service.hpp"

namespace vdt::launcher {

class Supervisor {
 public:
  Supervisor(runtime::ServiceContext& ctx, LaunchPlan plan, InstallDirs dirs);
  // Until the launcher is asked to stop (or a service fails to come up at start: exit 1).
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  struct Managed {
    ServiceSpec spec;
    std::unique_ptr<faults::Process> process;
    Clock::time_point started;
    std::optional<Clock::time_point> restart_at;
    double backoff_s = 0;
    int restarts = 0;       // in a row, since the last stable run
    int total_restarts = 0;
    bool ready = false;
    bool gave_up = false;
  };

  faults::ProcessSpec process_spec(const ServiceSpec& s) const;
  void launch(Managed& m);
  bool is_ready(Managed& m);
  bool wait_ready(Managed& m);
  void supervise(Managed& m);
  void stop_all();
  void say(msg::Severity severity, const std::string& code, const std::string& text);

  runtime::ServiceContext& ctx_;
  LaunchPlan plan_;
  InstallDirs dirs_;
  std::vector<Managed> managed_;
  std::mutex mutex_;
  std::map<int32_t, msg::ServiceState> health_by_pid_;
};

}  // namespace vdt::launcher
