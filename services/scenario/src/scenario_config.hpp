// The scenario file: which vehicle, which service configs, the operator's script and the timing margins.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "vdt/config/config.hpp"

namespace vdt::scenario {

enum class StepKind { Takeoff, Velocity, Hold, Land };

struct Step {
  std::string name;
  StepKind kind = StepKind::Hold;
  double velocity_ned_mps[3] = {0, 0, 0};  // Velocity
  double altitude_m = 0;                   // Takeoff: height above the take-off point
  double duration_s = 0;                   // how long the step lasts (Takeoff/Land: the longest it may take)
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
  std::vector<Step> steps;
};

// Reads root["scenario"]; a bad value throws config::ConfigError naming file, line and key.
ScenarioConfig read_scenario(const config::Node& root);

}  // namespace vdt::scenario
