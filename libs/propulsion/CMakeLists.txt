vdt_add_library(vdt_propulsion
  SOURCES
    src/errors.cpp
    src/cubic_spline.cpp
    src/thrust_curve.cpp
    src/propeller.cpp
    src/motor.cpp
    src/battery.cpp
    src/rate_limited_actuator.cpp
    src/rotor_geometry.cpp
    src/propulsion_system.cpp
    src/ruddervator_mixer.cpp
    src/control_surfaces.cpp
    src/edge_units.cpp
  DEPS Eigen3::Eigen)
