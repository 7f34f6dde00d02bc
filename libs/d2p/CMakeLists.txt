# vdt::d2p - the D2P bridge's logic (setpoint shaping, commands, engagement, safety, link monitor, telemetry);
# no DDS and no sockets: services/d2p-gateway wires it to the bus and to UDP.
vdt_add_library(vdt_d2p
  SOURCES
    src/types.cpp
    src/setpoint_shaper.cpp
    src/command_client.cpp
    src/link_monitor.cpp
    src/telemetry.cpp
    src/lead_compensator.cpp
    src/bridge.cpp
  DEPS vdt::mavlink Eigen3::Eigen)
