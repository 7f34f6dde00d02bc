// What the one-vehicle runner (runner.hpp) and the fleet runner (fleet_runner.hpp) both do: read a part's log,
// turn a VehicleState into a metrics sample, build an operator's command for a step, poll for a condition while
// watching the parts and the stop signal, and name the services that have not reported RUNNING.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "child.hpp"
#include "metrics.hpp"
#include "scenario_config.hpp"
#include "text.hpp"
#include "vdt/runtime/service.hpp"

namespace vdt::scenario {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline StateSample sample_of(const msg::VehicleState& s) {
  const auto& p = s.position_ned_m();
  const auto& v = s.velocity_ned_mps();
  return {s.stamp_ns(), {p.x(), p.y(), p.z()}, {v.x(), v.y(), v.z()}};
}

// A measured value for a Markdown summary: decimals fixed for a reader, "n/a" where nothing was measured (null,
// or with `negative_unmeasured` the metrics' -1).
inline std::string shown(const nlohmann::json& v, int digits = 3, bool negative_unmeasured = false) {
  if (v.is_number_float()) return negative_unmeasured && v.get<double>() < 0 ? "n/a" : fixed(v.get<double>(), digits);
  if (v.is_null()) return "n/a";
  return v.is_string() ? v.get<std::string>() : v.dump();
}

// The OperatorCommand of an operator step (Takeoff, Velocity, Land; anything else is Hold), yaw held.
msg::OperatorCommand operator_command(const std::string& vehicle_id, uint32_t sequence, const std::string& operator_id,
                                      const Step& st, int64_t stamp_ns);

// Polls `pred` every 20 ms; false (with the failure named in `failures`) if `alive()` said a part died, the stop
// signal came or time ran out; `why_not`, if given, says on a timeout what was still missing.
template <class Pred, class Alive, class Stop>
bool poll_until(Pred pred, Alive alive, const Stop& stop, double timeout_s, const std::string& what,
                const std::function<std::string()>& why_not, std::vector<std::string>& failures) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!pred()) {
    if (!alive()) return false;
    if (stop.stop_requested()) {
      failures.push_back("stopped by a signal while waiting for " + what);
      return false;
    }
    if (std::chrono::steady_clock::now() > end) {
      const std::string missing = why_not ? why_not() : std::string();
      failures.push_back("timed out after " + number(timeout_s) + " s waiting for " + what +
                         (missing.empty() ? "" : ": " + missing));
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// Each of `services` (name, pid) whose newest ServiceHealth in `health` (service -> (pid, state)) is not
// RUNNING (or, with `degraded_ok`, DEGRADED) from that pid, with what it did report: empty when all are up.
std::string not_running_in(const std::map<std::string, std::pair<int32_t, msg::ServiceState>>& health,
                           const std::vector<std::pair<std::string, pid_t>>& services, bool degraded_ok = false);

// Every part stopped in reverse start order (SIGTERM, then SIGKILL after `timeout_s`): one that does not stop
// in time or exits non-zero is a failure; one a fault step killed on purpose is only reported.
inline void stop_children(std::vector<std::unique_ptr<Child>>& children, double timeout_s,
                          std::vector<std::string>& failures, const std::function<void(const std::string&)>& say) {
  for (auto it = children.rbegin(); it != children.rend(); ++it) {
    auto& c = **it;
    if (c.killed_as_fault()) {
      say(c.name() + " was killed by the scenario (fault)");
      continue;
    }
    const bool was_running = c.running();
    auto rc = c.stop(std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)));
    if (!rc) {
      failures.push_back(c.name() + " did not stop within " + number(timeout_s) + " s (killed)");
      continue;
    }
    if (*rc != 0) {
      failures.push_back(c.name() + " exited with " + std::to_string(*rc) + " (log " + c.log_file().string() + ")");
      say(c.name() + " exited with " + std::to_string(*rc));
    } else if (was_running) {
      say(c.name() + " stopped cleanly");
    }
  }
}

}  // namespace vdt::scenario
