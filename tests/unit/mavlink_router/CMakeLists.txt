# Unit tests of vdt::mavlink_router (sockets only on 127.0.0.1, ports chosen by the kernel).
vdt_add_test(test_mavlink_router_routing SOURCES test_mavlink_router_routing.cpp DEPS vdt::mavlink_router)
vdt_add_test(test_mavlink_router_config SOURCES test_mavlink_router_config.cpp DEPS vdt::mavlink_router)
vdt_add_test(test_mavlink_router_udp SOURCES test_mavlink_router_udp.cpp DEPS vdt::mavlink_router)
vdt_add_test(test_udp_link SOURCES test_udp_link.cpp DEPS vdt::mavlink_router)
# Own binary: it replaces the global operator new to count allocations.
vdt_add_test(test_mavlink_router_alloc SOURCES test_mavlink_router_alloc.cpp alloc_counter.cpp DEPS vdt::mavlink_router)
