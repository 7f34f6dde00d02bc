vdt_add_bench(bench_mcap_write SOURCES bench_mcap_write.cpp DEPS vdt::mcap)
