# vdt::twin - the digital twins of flight-dynamics and their rules (commands, re-anchoring, VTOL events, AeroDB
# offers and swaps), without the bus: services/flight-dynamics wires it to DDS and to the clock. FleetScheduler
# spreads the twins over worker threads, each on its own absolute deadlines.
vdt_add_library(vdt_twin
  SOURCES src/twin.cpp src/command_check.cpp src/fleet.cpp src/mission.cpp src/lateness.cpp src/fleet_scheduler.cpp
  DEPS vdt::vehicle vdt::control vdt::aero vdt::msg vdt::app)
vdt_add_executable(kp2-mission-compare SOURCES tools/mission_compare.cpp DEPS vdt::twin vdt::plot CLI11::CLI11)
