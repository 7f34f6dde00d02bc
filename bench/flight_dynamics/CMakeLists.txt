vdt_add_bench(bench_state_jitter SOURCES bench_state_jitter.cpp DEPS vdt::bus)
add_dependencies(bench_state_jitter flight-dynamics kp2_aerodb)
