# Process basics shared by every program, with or without the bus: options, config, logging, shutdown, the
# real-time policy of a deadline-bound thread, the pace of a periodic loop.
configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/vdt/app/version.hpp @ONLY)
vdt_add_library(vdt_app
  SOURCES src/logger.cpp src/stop_signal.cpp src/program.cpp src/realtime.cpp src/pacer.cpp
  DEPS vdt::config CLI11::CLI11 Threads::Threads
  PRIVATE_DEPS spdlog::spdlog)
target_include_directories(vdt_app PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
