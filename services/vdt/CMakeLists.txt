# vdt: the command-line observer of the bus.
vdt_add_executable(vdt
  SOURCES src/main.cpp src/observer.cpp src/list.cpp src/echo.cpp src/rate.cpp src/health.cpp src/pub.cpp
          src/recover.cpp src/replay.cpp src/export.cpp src/report.cpp src/fly.cpp src/fly_keys.cpp src/fault.cpp
          src/aerodb.cpp src/heading_series.cpp src/signing.cpp
  DEPS vdt::bus vdt::app vdt::recorder vdt::plot PkgConfig::SQLITE3 vdt::faults
       vdt::mavlink vdt::mavlink_router)
