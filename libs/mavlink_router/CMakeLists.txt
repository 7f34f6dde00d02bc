# vdt::mavlink_router - UDP endpoints and MAVLink routing in the manner of mavlink-router; no DDS.
vdt_add_library(vdt_mavlink_router
  SOURCES
    src/address.cpp
    src/config.cpp
    src/endpoint.cpp
    src/router.cpp
    src/stats_text.cpp
    src/udp_link.cpp
    src/udp_router.cpp
    src/udp_socket.cpp
  DEPS vdt::mavlink vdt::config)
