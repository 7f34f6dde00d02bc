# The service runtime: options, config, bus participant, health, events, clean stop.
vdt_add_library(vdt_runtime
  SOURCES src/service.cpp src/health.cpp src/systemd_notify.cpp
  DEPS vdt::bus vdt::app vdt::config)
