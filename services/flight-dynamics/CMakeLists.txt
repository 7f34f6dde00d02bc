vdt_add_executable(flight-dynamics
  SOURCES src/main.cpp
  DEPS vdt::runtime vdt::twin vdt::aero)
