vdt_add_bench(bench_mavlink_codec SOURCES bench_mavlink_codec.cpp DEPS vdt::mavlink)
