# vdt::px4sim - PX4's behaviour at its MAVLink interface (commander, Offboard rules, telemetry), socket-free
# and DDS-free, over the libs/control autopilot (docs/VEHICLE_SIM.md).
vdt_add_library(vdt_px4sim
  SOURCES
    src/errors.cpp
    src/params.cpp
    src/nav_state.cpp
    src/setpoint.cpp
    src/commander.cpp
    src/control_autopilot.cpp
    src/telemetry.cpp
    src/sensor_noise.cpp
    src/mission.cpp
    src/param_protocol.cpp
    src/mission_protocol.cpp
    src/px4_node.cpp
    src/signing_store.cpp
  DEPS vdt::control vdt::mavlink vdt::vehicle vdt::config Eigen3::Eigen)
