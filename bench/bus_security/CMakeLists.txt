# The cost of DDS Security (latency, CPU) against the plain bus, and discovery time with and without the
# discovery server (docs/DEPLOYMENT.md, "Measured").
vdt_add_bench(bench_bus_security SOURCES bench_bus_security.cpp DEPS vdt::bus vdt::app)
