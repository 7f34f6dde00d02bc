# The assembled KP-2 vehicle model (docs/VEHICLE_MODEL.md): rigid body + propulsion + surfaces + AeroDB + gear.
vdt_add_library(vdt_vehicle
  SOURCES
    src/errors.cpp
    src/parameters.cpp
    src/kp2_model.cpp
    src/simulator.cpp
    src/load_parameters.cpp
    src/aerodb_location.cpp
  DEPS vdt::dynamics vdt::propulsion vdt::aero vdt::config Eigen3::Eigen)
# Where the build put the generated KP-2 AeroDB: a default for programs, overridable at run time.
target_compile_definitions(vdt_vehicle PRIVATE VDT_KP2_AERODB_DEFAULT="${VDT_KP2_AERODB_FILE}")
add_dependencies(vdt_vehicle kp2_aerodb)
