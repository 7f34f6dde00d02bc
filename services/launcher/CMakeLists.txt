# vdt-launch: one host's services from its launch file (deploy/hosts/), health-gated, restarted, stopped.
vdt_add_executable(vdt-launch
  SOURCES src/main.cpp src/launch_file.cpp src/supervisor.cpp
  DEPS vdt::runtime vdt::faults)
