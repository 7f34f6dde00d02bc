vdt_add_bench(bench_mavlink_router SOURCES bench_mavlink_router.cpp DEPS vdt::mavlink_router)
