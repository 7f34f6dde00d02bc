vdt_add_bench(bench_state_jitter SOURCES bench_state_jitter.cpp DEPS vdt::bus)
add_dependencies(bench_state_jitter flight-dynamics kp2_aerodb)
vdt_add_bench(bench_aerodb_swap SOURCES bench_aerodb_swap.cpp DEPS vdt::bus vdt::aero)
add_dependencies(bench_aerodb_swap flight-dynamics aerodb-service kp2_aerodb)
