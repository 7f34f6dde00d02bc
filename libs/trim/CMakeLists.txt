# Steady-flight trim of the KP-2 vehicle model with Ipopt (docs/VEHICLE_MODEL.md).
vdt_add_library(vdt_trim
  SOURCES
    src/trim_problem.cpp
    src/ipopt_adapter.cpp
    src/polish.cpp
    src/trim.cpp
    src/tilt_schedule.cpp
  DEPS vdt::vehicle Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::IPOPT)

add_subdirectory(tools)
