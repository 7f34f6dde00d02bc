# console: the operator's web console (docs/VR_CONSOLE.md).
# vdt_web: the HTTP/WebSocket/MJPEG server on Boost.Beast, shared with the vr-renderer.
vdt_add_library(vdt_web SOURCES http/src/server.cpp DEPS Boost::headers Threads::Threads)
target_include_directories(vdt_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/http/include)
# vdt_console: what the page may send and the dead-man / confirmation rules, without DDS.
vdt_add_library(vdt_console SOURCES src/protocol.cpp src/deadman.cpp src/config.cpp
  DEPS vdt::config nlohmann_json::nlohmann_json)
vdt_add_executable(console SOURCES src/main.cpp src/console_service.cpp src/static_files.cpp
  DEPS vdt::console vdt::web vdt::runtime vdt::bus)
target_compile_definitions(console PRIVATE VDT_CONSOLE_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/web")
