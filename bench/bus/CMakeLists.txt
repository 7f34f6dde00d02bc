vdt_add_bench(bench_bus_latency SOURCES bench_bus_latency.cpp DEPS vdt::bus vdt::app)
