# Reliable delivery under loss: the bus's writer heartbeat (100 ms) against Fast DDS's default (3 s), in a
# network namespace with iptables loss (docs/DEPLOYMENT.md "QoS under loss"). Needs root.
vdt_add_bench(bench_bus_loss SOURCES bench_bus_loss.cpp DEPS vdt::bus)
