# Tests that start real processes on a real DDS bus and real UDP sockets.
add_executable(runtime_probe runtime_probe.cpp)
target_link_libraries(runtime_probe PRIVATE vdt::runtime)
set_target_properties(runtime_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
vdt_target_defaults(runtime_probe)

vdt_add_test(test_runtime_processes SOURCES test_runtime_processes.cpp
  DEPS vdt::bus vdt::test_support LABELS integration TIMEOUT 300)
add_dependencies(test_runtime_processes runtime_probe vdt)

vdt_add_test(test_aerodb_service SOURCES test_aerodb_service.cpp
  DEPS vdt::bus vdt::aero vdt::test_support LABELS integration TIMEOUT 120)
add_dependencies(test_aerodb_service aerodb-service kp2_aerodb)

# Recorder: the DDS-free pipeline, then real recorder / vdt processes on a real bus (record, kill -9 + recover,
# replay timing, export, report, bad config), with the independent npm MCAP reader when node is present.
vdt_add_test(test_recorder_pipeline SOURCES test_recorder_pipeline.cpp DEPS vdt::recorder)
vdt_add_test(test_recorder SOURCES test_recorder.cpp
  DEPS vdt::recorder vdt::test_support PkgConfig::SQLITE3 ${OpenCV_LIBS} LABELS "integration;interop" TIMEOUT 600)
target_include_directories(test_recorder SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_recorder recorder vdt)
