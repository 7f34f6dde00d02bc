# The real d2p-gateway process with 1 and 100 vehicles against scripted aircraft, both setpoint triggers beside
# the bus alone (this program with --bus-probe); needs the test helpers that start and stop processes.
if(TARGET vdt_test_support)
  vdt_add_bench(bench_d2p_gateway SOURCES bench_d2p_gateway.cpp
    DEPS vdt::bus vdt::app vdt::mavlink vdt::mavlink_router vdt::test_support)
  add_dependencies(bench_d2p_gateway d2p-gateway)
endif()
