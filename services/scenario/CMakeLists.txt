# vdt-scenario: the tele-operation scenario as one job (docs/SCENARIO.md).
vdt_add_executable(vdt-scenario
  SOURCES src/main.cpp src/runner.cpp src/steps.cpp src/report.cpp src/faults.cpp src/link_relay.cpp
          src/scenario_config.cpp src/child.cpp src/metrics.cpp src/fleet_runner.cpp src/fleet_steps.cpp
          src/fleet_report.cpp src/freeze_step.cpp src/bus_fault_step.cpp
  DEPS vdt::runtime vdt::bus vdt::config vdt::mavlink vdt::mavlink_router vdt::faults nlohmann_json::nlohmann_json)
add_dependencies(vdt-scenario vehicle-sim aerodb-service flight-dynamics d2p-gateway recorder vdt)
# A signed flight (scenario.signing): the run's key for both sides.
target_sources(vdt-scenario PRIVATE src/signing_setup.cpp)
