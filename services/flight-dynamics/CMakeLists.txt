vdt_add_executable(flight-dynamics
  SOURCES src/main.cpp src/twin.cpp src/command_check.cpp
  DEPS vdt::runtime vdt::control vdt::vehicle vdt::aero)
