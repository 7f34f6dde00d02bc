# vdt: the command-line observer of the bus.
vdt_add_executable(vdt
  SOURCES src/main.cpp src/observer.cpp src/list.cpp src/echo.cpp src/rate.cpp src/health.cpp src/pub.cpp
  DEPS vdt::bus vdt::app)
