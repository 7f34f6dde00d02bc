vdt_add_bench(bench_control SOURCES bench_control.cpp DEPS vdt::control vdt::vehicle vdt::trim)
