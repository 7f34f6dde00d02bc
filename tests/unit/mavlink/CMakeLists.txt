# Unit tests of vdt::mavlink.
vdt_add_test(test_mavlink_definitions SOURCES test_mavlink_definitions.cpp DEPS vdt::mavlink)
vdt_add_test(test_mavlink_codec SOURCES test_mavlink_codec.cpp DEPS vdt::mavlink)
vdt_add_test(test_mavlink_parser SOURCES test_mavlink_parser.cpp DEPS vdt::mavlink)
vdt_add_test(test_mavlink_signing SOURCES test_mavlink_signing.cpp DEPS vdt::mavlink)
# Own binary: it replaces the global operator new to count allocations.
vdt_add_test(test_mavlink_alloc SOURCES test_mavlink_alloc.cpp DEPS vdt::mavlink)

# Interop with node-mavlink (tests/interop/mavlink): a fixture installs the pinned npm packages when
# node_modules is missing, then the test exchanges frames with interop.js through files.
find_program(VDT_NODE_EXECUTABLE node)
find_program(VDT_NPM_EXECUTABLE npm)
find_package(nlohmann_json 3 REQUIRED)
if(VDT_NODE_EXECUTABLE AND VDT_NPM_EXECUTABLE)
  set(interop_dir ${PROJECT_SOURCE_DIR}/tests/interop/mavlink)
  vdt_add_test(test_mavlink_interop SOURCES ${interop_dir}/test_mavlink_interop.cpp
               DEPS vdt::mavlink nlohmann_json::nlohmann_json LABELS "unit;interop" TIMEOUT 300)
  target_include_directories(test_mavlink_interop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_mavlink_interop PRIVATE VDT_NODE_EXECUTABLE="${VDT_NODE_EXECUTABLE}"
                                                          VDT_INTEROP_DIR="${interop_dir}")
  add_test(NAME test_mavlink_interop_npm
           COMMAND ${CMAKE_COMMAND} -DNPM=${VDT_NPM_EXECUTABLE} -DDIR=${interop_dir}
                   -P ${interop_dir}/ensure_node_modules.cmake)
  set_tests_properties(test_mavlink_interop_npm PROPERTIES FIXTURES_SETUP mavlink_npm TIMEOUT 600
                                                           LABELS "unit;interop")
  set_tests_properties(test_mavlink_interop PROPERTIES FIXTURES_REQUIRED mavlink_npm)
else()
  message(WARNING "node/npm not found: test_mavlink_interop (node-mavlink cross-check) is not built")
endif()
