vdt_add_bench(bench_vehicle SOURCES bench_vehicle.cpp DEPS vdt::vehicle vdt::trim)
