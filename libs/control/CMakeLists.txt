# The KP-2 autopilot (docs/CONTROL.md): PX4-style multicopter cascade, fixed-wing TECS/L1, VTOL transitions,
# control allocation and the flight modes.
vdt_add_library(vdt_control
  SOURCES
    src/errors.cpp
    src/param_table.cpp
    src/vehicle_state.cpp
    src/control_math.cpp
    src/position_control.cpp
    src/velocity_control.cpp
    src/thrust_control.cpp
    src/attitude_control.cpp
    src/rate_control.cpp
    src/allocator.cpp
    src/tecs.cpp
    src/l1_guidance.cpp
    src/fw_navigator.cpp
    src/back_transition_brake.cpp
    src/fw_attitude_control.cpp
    src/vtol_transition.cpp
    src/setpoint.cpp
    src/land_detector.cpp
    src/load_gains.cpp
    src/parameter_reference.cpp
    src/flight_controller.cpp
  DEPS vdt::vehicle vdt::propulsion vdt::dynamics vdt::config Eigen3::Eigen)
# The parameter reference from the tables: control-params-doc --output docs/CONTROL_PARAMETERS.md
vdt_add_executable(control-params-doc SOURCES tools/control_params_doc.cpp DEPS vdt::control)
