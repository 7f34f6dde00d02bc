vdt_add_bench(bench_recorder SOURCES bench_recorder.cpp DEPS vdt::recorder)
