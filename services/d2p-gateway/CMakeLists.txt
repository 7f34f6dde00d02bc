# d2p-gateway: the D2P bridge as a service. vdt::d2p_gateway (config + bus/UDP wiring) is shared with the
# integration test and the benchmark; the logic itself is vdt::d2p (libs/d2p, no DDS).
vdt_add_library(vdt_d2p_gateway
  SOURCES src/config.cpp src/messages.cpp src/gateway.cpp
  DEPS vdt::d2p vdt::bus vdt::config vdt::mavlink_router vdt::app)
vdt_add_executable(d2p-gateway SOURCES src/main.cpp DEPS vdt::d2p_gateway vdt::runtime)
