# mavlink-router: MAVLink between UDP endpoints (vdt::mavlink_router). No DDS: only libs/app at its edge.
vdt_add_executable(mavlink-router
  SOURCES src/main.cpp src/stats_log.cpp
  DEPS vdt::mavlink_router vdt::app)
