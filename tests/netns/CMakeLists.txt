# Tests on network namespaces (run as root; each creates and removes its own namespaces, veths, bridge and
# iptables rules, also when it fails). They run the installation (cmake --install of this build).
set(VDT_NETNS_PROGRAMS vdt vdt-launch flight-dynamics aerodb-service recorder d2p-gateway vehicle-sim kp2_aerodb)
add_library(vdt_netns_site STATIC site.cpp flight.cpp)
target_link_libraries(vdt_netns_site PUBLIC vdt::faults nlohmann_json::nlohmann_json)
target_compile_definitions(vdt_netns_site PRIVATE VDT_BINARY_DIR="${CMAKE_BINARY_DIR}")
vdt_target_defaults(vdt_netns_site)

vdt_add_test(test_multihost SOURCES test_multihost.cpp DEPS vdt_netns_site LABELS netns TIMEOUT 900)
add_dependencies(test_multihost ${VDT_NETNS_PROGRAMS})

vdt_add_test(test_bus_faults SOURCES test_bus_faults.cpp DEPS vdt_netns_site LABELS netns TIMEOUT 900)
add_dependencies(test_bus_faults ${VDT_NETNS_PROGRAMS})

# Each flies the whole system across four namespaces: alone, so that the twin is not starved of CPU by other
# tests on a 2-core machine (it then reports DEGRADED and the gateway holds, as it should, but the square fails).
set_tests_properties(test_multihost test_bus_faults PROPERTIES RUN_SERIAL TRUE)
