# The cost per vehicle as the fleet of twins grows (docs/FLEET.md): the twins alone and the real flight-dynamics
# on a real bus, 1 to 100 twins, the single twin as the baseline; needs the test helpers that start processes.
if(TARGET vdt_test_support)
  vdt_add_bench(bench_fleet SOURCES bench_fleet.cpp
    DEPS vdt::twin vdt::bus vdt::aero vdt::plot vdt::test_support CLI11::CLI11 nlohmann_json::nlohmann_json)
  add_dependencies(bench_fleet flight-dynamics kp2_aerodb)
endif()
