# Frame pipeline throughput on this machine's GL (llvmpipe without a GPU), beside a clear-and-read-back baseline.
vdt_add_bench(bench_render SOURCES bench_render.cpp DEPS vdt::render)
# State-to-photon and key-to-bus latency with the real processes and headless Chromium (needs node and
# tests/browser/node_modules: run test_console_browser_npm or `npm ci` in tests/browser once).
find_program(VDT_NODE_EXECUTABLE node)
if(VDT_WITH_BUS AND TARGET vdt::test_support AND VDT_NODE_EXECUTABLE)
  vdt_add_bench(bench_latency SOURCES bench_latency.cpp DEPS vdt::bus vdt::test_support nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_latency PRIVATE VDT_NODE_EXECUTABLE="${VDT_NODE_EXECUTABLE}")
  target_include_directories(bench_latency PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
  target_link_libraries(bench_latency PRIVATE Boost::headers)
  add_dependencies(bench_latency console vr-renderer)
endif()
