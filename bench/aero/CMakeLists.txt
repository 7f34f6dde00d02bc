vdt_add_bench(bench_aero_lookup SOURCES bench_aero_lookup.cpp DEPS vdt::aero vdt::aero_gen)
target_compile_definitions(bench_aero_lookup PRIVATE VDT_KP2_AERODB="${VDT_KP2_AERODB_FILE}")
add_dependencies(bench_aero_lookup kp2_aerodb)
