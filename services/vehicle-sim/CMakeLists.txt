# vehicle-sim: the aircraft stand-in that speaks only MAVLink over UDP, like PX4 SITL (docs/VEHICLE_SIM.md).
# No DDS: vdt::px4sim over the KP-2 model and the libs/control autopilot, libs/app at its edge.
vdt_add_executable(vehicle-sim
  SOURCES src/main.cpp src/sim_config.cpp src/vehicle_loop.cpp src/aircraft_group.cpp
  DEPS vdt::px4sim vdt::mavlink vdt::mavlink_router vdt::vehicle vdt::control vdt::app vdt::config)
