vdt_add_executable(surrogate-trainer
  SOURCES src/main.cpp src/job.cpp
  DEPS vdt::runtime vdt::aero_fusion)
