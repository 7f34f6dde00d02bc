// The scenario runner: starts every part of the tele-operation loop as its own process, watches the bus,
// engages, flies the steps (operator commands and injected faults), disengages, stops everything in reverse
// order and writes the report. Its pieces: runner.cpp (processes, bus, engagement), steps.cpp (the script),
// report.cpp (summary and plots).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "child.hpp"
#include "faults.hpp"
#include "link_relay.hpp"
#include "metrics.hpp"
#include "run_helpers.hpp"
#include "scenario_config.hpp"
#include "text.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/service.hpp"

namespace vdt::scenario {

using runtime::wall_clock_ns;

// What the bus tells the scenario, updated by the reader callbacks.
struct Observed {
  std::mutex mutex;
  std::map<std::string, std::pair<int32_t, msg::ServiceState>> health;  // service -> (pid, state)
  msg::LinkStatus link;
  bool have_link = false;
  msg::VehicleState twin, physical;
  bool have_twin = false, have_physical = false;
  std::vector<LinkEvent> link_events;        // each change of link up or engaged, gateway-stamped
  std::optional<int64_t> engaged_since_ns;   // the open engaged window
  std::vector<int64_t> setpoint_stamps;      // every ControlSetpoint's send time
  int engage_rejections = 0;                 // engage.rejected events from the gateway
};

class Runner {
 public:
  Runner(runtime::ServiceContext& ctx, const ScenarioConfig& cfg, std::filesystem::path run_dir,
         std::filesystem::path bin_dir);
  int run();
  void say(const std::string& line);
  void stop_all();

 private:
  Child& start(const std::string& program, std::vector<std::string> args);
  Child* child(const std::string& name);  // the newest of that name (a restarted part replaces the killed one)
  bool all_alive();
  // `why_not`, if given, says on a timeout what was still missing.
  template <class Pred>
  bool wait_until(Pred pred, double timeout_s, const std::string& what,
                  const std::function<std::string()>& why_not = {});
  int start_vehicle_sim();
  std::filesystem::path gateway_config_for(int port);
  // Each of `services` (name, pid) that has not reported RUNNING, with what it did report: empty when all have.
  std::string not_running(const std::vector<std::pair<std::string, pid_t>>& services);
  msg::EngagementState engagement();
  void on_link_status(const msg::LinkStatus& l);
  void progress(const std::string& step, double t);
  void request(msg::EngagementAction action);
  bool engage_aircraft(double timeout_s);
  void disengage_at_end();
  void wait_for_disarm();

  // steps.cpp
  void fly(bus::Writer<msg::OperatorCommand>& commands);
  void send_operator_command(bus::Writer<msg::OperatorCommand>& commands, const Step& st);
  void run_operator_step(bus::Writer<msg::OperatorCommand>& commands, const Step& st);
  std::optional<int64_t> kill_part(const std::string& name, const Step& st);
  void kill_twin(const Step& st);
  void freeze_twin(const Step& st);  // freeze_step.cpp
  void kill_gateway(const Step& st);
  std::optional<GatewayRestart> restart_gateway(const std::string& step);
  void cut_link(const Step& st);
  void degrade_link(const Step& st);
  void lose_on_bus(const Step& st);  // bus_fault_step.cpp
  void land_aircraft(const Step& st);
  bool pause(double seconds, const std::string& step);

  // report.cpp
  void write_report(const nlohmann::json& measured);

  runtime::ServiceContext& ctx_;
  const ScenarioConfig& cfg_;
  std::filesystem::path run_dir_, bin_dir_;
  std::vector<std::string> failures_;
  std::vector<std::unique_ptr<Child>> children_;
  std::optional<LinkRelay> relay_;
  std::filesystem::path gateway_config_;  // the one made for this run (the aircraft's or the relay's port)
  std::optional<bus::Writer<msg::EngagementCommand>> engage_writer_;
  FaultBounds bounds_;
  Observed obs_;
  Metrics metrics_;
  nlohmann::json faults_ = nlohmann::json::array();
  uint32_t op_sequence_ = 0, engage_sequence_ = 0;
  std::chrono::steady_clock::time_point t0_, last_progress_;
};

template <class Pred>
bool Runner::wait_until(Pred pred, double timeout_s, const std::string& what,
                        const std::function<std::string()>& why_not) {
  return poll_until(pred, [this] { return all_alive(); }, ctx_.stop(), timeout_s, what, why_not, failures_);
}

}  // namespace vdt::scenario
