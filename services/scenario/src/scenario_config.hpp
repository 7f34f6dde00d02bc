// The scenario file: which vehicle, which service configs, the operator's script and the timing margins.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vdt/config/config.hpp"

namespace vdt::scenario {

// Operator steps (Takeoff .. Land) go to the twin; Engage and AircraftLand go to the gateway; KillTwin,
// KillGateway, LinkOutage and LinkDegrade are the faults a test team injects (docs/SCENARIO.md, "Faults").
enum class StepKind {
  Takeoff, Velocity, Hold, Land, Engage, AircraftLand, KillTwin, KillGateway, LinkOutage, LinkDegrade, FreezeTwin,
  BusLoss
};

struct Step {
  std::string name;
  StepKind kind = StepKind::Hold;
  double velocity_ned_mps[3] = {0, 0, 0};  // Velocity
  double altitude_m = 0;                   // Takeoff: height above the take-off point
  double loss_ratio = 0;                   // LinkDegrade: share of datagrams lost, each way; BusLoss: of the
                                           // bus's packets, dropped as they arrive
  std::optional<double> burst_length;      // LinkDegrade: mean run of consecutive losses; none: independent
  double delay_s = 0;                      // LinkDegrade: added to every datagram, each way
  double jitter_s = 0;                     // LinkDegrade: plus 0..jitter_s per datagram (reorders them)
  bool restart = false;                    // KillGateway: start a new gateway after duration_s
  double duration_s = 0;  // how long the step lasts (Takeoff, Land, Engage, AircraftLand: the longest it may take)
  std::optional<int> vehicle;  // a fleet: the one vehicle (1-based) a fault or an engage aims at; none: every one
};

// A fleet run (fleet_runner.hpp): one vehicle-sim with `count` aircraft, one flight-dynamics with `count` twins,
// one d2p-gateway streaming them all. Vehicle i (1-based) is `<id_prefix><i>`, starts (twin and aircraft) at
// (i - 1) * spacing_ned_m, and flies the same script from there: each its own square.
struct FleetOptions {
  int count = 4;
  std::string id_prefix = "kp2-";
  double spacing_ned_m[3] = {0, 15, 0};
  int report_plots_max = 4;  // vdt report for the first this many vehicles (and any faulted one)
};

struct ScenarioConfig {
  std::string vehicle_id;
  std::string operator_id = "scenario";
  std::filesystem::path vehicle_sim_config, aerodb_config, flight_dynamics_config, gateway_config,
      recorder_config;
  int aircraft_port = 14580;  // 0: vehicle-sim picks a free port, the gateway is told
  double health_timeout_s = 20;
  double engage_timeout_s = 15;
  double stop_timeout_s = 10;
  double command_resend_s = 1.0;  // a velocity command is repeated this often (an operator's stick)
  double fault_margin_s = 0.5;    // a fault's Hold must come within COM_OF_LOSS_T plus this
  bool link_relay = false;        // route the gateway's link through the scenario's relay (every fault needs it)
  bool signing = false;           // a fresh MAVLink signing key for both sides (signing_setup.hpp)
  std::optional<FleetOptions> fleet;
  // services.vr_renderer: started with --save-frames RUN/frames --save-max renderer_frames (and --port 0);
  // the run fails unless it saved at least one frame.
  std::optional<std::filesystem::path> vr_renderer_config;
  int renderer_frames = 5;
  std::vector<Step> steps;
};

// Reads root["scenario"]; a bad value throws config::ConfigError naming file, line and key.
ScenarioConfig read_scenario(const config::Node& root);

std::string_view name(StepKind k);

}  // namespace vdt::scenario
