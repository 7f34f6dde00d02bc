// The fleet scenario (scenario.fleet): N aircraft flown at once through the whole loop. One vehicle-sim with N
// instances (port and MAV_SYS_ID offsets as PX4's multi-vehicle SITL), one flight-dynamics with N twins, one
// d2p-gateway streaming every aircraft, the recorder (and optionally the vr-renderer); each vehicle starts at
// its own offset and flies the script from there. Every figure is kept per vehicle (setpoint rate, latency,
// sync error) with the fleet's worst case beside them; a fault step aims at one vehicle's link (its own relay)
// and is judged twice: the vehicle hit must fail safe as in the one-vehicle scenario, every other vehicle must
// keep flying as if nothing happened.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child.hpp"
#include "faults.hpp"
#include "link_relay.hpp"
#include "metrics.hpp"
#include "runner.hpp"
#include "scenario_config.hpp"
#include "vdt/bus/writer.hpp"
#include "vdt/runtime/service.hpp"

namespace vdt::scenario {

// One vehicle of the fleet as the scenario sees it.
struct FleetVehicle {
  int index = 0;  // 1-based
  std::string id;
  int sysid = 0;
  int aircraft_port = 0;  // the vehicle-sim instance's port
  int gateway_port = 0;   // what the gateway talks to: the aircraft, or the relay before it
  double start_ned[3] = {0, 0, 0};
  std::unique_ptr<LinkRelay> relay;  // only for a vehicle that a fault step aims at
  Observed obs;
  Metrics metrics;
  std::vector<std::string> failures;  // this vehicle's, also in the run's list with the id in front
  nlohmann::json faults = nlohmann::json::array();
  nlohmann::json unaffected = nlohmann::json::array();  // how it flew through another vehicle's fault
  std::string last_stop_reason;  // the gateway's newest safety.stop / engagement event about it (guarded by obs.mutex)
};

class FleetRunner {
 public:
  FleetRunner(runtime::ServiceContext& ctx, const ScenarioConfig& cfg, std::filesystem::path run_dir,
              std::filesystem::path bin_dir);
  int run();
  void say(const std::string& line);
  void stop_all();

 private:
  Child& start(const std::string& program, std::vector<std::string> args);
  bool all_alive();
  template <class Pred>
  bool wait_until(Pred pred, double timeout_s, const std::string& what,
                  const std::function<std::string()>& why_not = {});
  bool start_vehicle_sim();
  std::filesystem::path write_vehicle_sim_config();
  std::filesystem::path write_flight_dynamics_config();
  std::filesystem::path write_gateway_config();
  std::filesystem::path write_renderer_config();
  FleetVehicle* find(const std::string& id);
  std::string not_running(const std::vector<std::pair<std::string, pid_t>>& services);
  void on_link_status(FleetVehicle& v, const msg::LinkStatus& l);
  msg::EngagementState engagement(FleetVehicle& v);
  void request(FleetVehicle& v, msg::EngagementAction action);
  bool engage(const std::vector<FleetVehicle*>& which, double timeout_s);
  void disengage_at_end();
  void fail(FleetVehicle& v, const std::string& why);
  void progress(const std::string& step, double t);

  void fly(bus::Writer<msg::OperatorCommand>& commands);
  void send_operator_command(bus::Writer<msg::OperatorCommand>& commands, FleetVehicle& v, const Step& st);
  void run_operator_step(bus::Writer<msg::OperatorCommand>& commands, const Step& st);
  bool pause(double seconds, const std::string& step, bus::Writer<msg::OperatorCommand>* commands = nullptr,
             const Step* repeat = nullptr);
  void link_fault(bus::Writer<msg::OperatorCommand>& commands, const Step& st, const Step* flying);
  nlohmann::json judge_unaffected(FleetVehicle& v, int64_t begin_ns, int64_t end_ns, const std::string& step);
  void judge_engagement();  // after the script: who left ENGAGED without a fault of its own
  std::string stop_reason(FleetVehicle& v);

  nlohmann::json fleet_summary(nlohmann::json& per_vehicle);
  void write_report(const nlohmann::json& per_vehicle, const nlohmann::json& worst);

  runtime::ServiceContext& ctx_;
  const ScenarioConfig& cfg_;
  FleetOptions fleet_;
  std::filesystem::path run_dir_, bin_dir_;
  std::vector<std::string> failures_;
  std::vector<std::unique_ptr<Child>> children_;
  std::vector<std::unique_ptr<FleetVehicle>> vehicles_;
  std::optional<bus::Writer<msg::EngagementCommand>> engage_writer_;
  std::mutex health_mutex_;
  std::map<std::string, std::pair<int32_t, msg::ServiceState>> health_;
  FaultBounds bounds_;
  nlohmann::json renderer_;
  uint32_t op_sequence_ = 0, engage_sequence_ = 0;
  std::chrono::steady_clock::time_point t0_;
  std::optional<int64_t> landing_from_ns_;  // the first land step's start: the gateway may hand over from then on
};

template <class Pred>
bool FleetRunner::wait_until(Pred pred, double timeout_s, const std::string& what,
                             const std::function<std::string()>& why_not) {
  return poll_until(pred, [this] { return all_alive(); }, ctx_.stop(), timeout_s, what, why_not, failures_);
}

}  // namespace vdt::scenario
