# vr-renderer: the twin and the aircraft in 3D as JPEG frames over WebSocket and MJPEG (docs/VR_CONSOLE.md). The
# rendering itself is vdt::render (libs/render, no DDS); the web server is vdt::web (services/console/http).
vdt_add_executable(vr-renderer SOURCES src/main.cpp src/config.cpp src/renderer_service.cpp
  DEPS vdt::render vdt::web vdt::runtime vdt::bus nlohmann_json::nlohmann_json)
target_include_directories(vr-renderer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(vr-renderer PRIVATE VDT_SOURCE_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
