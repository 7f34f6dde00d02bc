# Helpers for tests that run real processes.
add_library(vdt_test_support STATIC src/child_process.cpp src/files.cpp)
add_library(vdt::test_support ALIAS vdt_test_support)
target_include_directories(vdt_test_support PUBLIC include)
target_compile_definitions(vdt_test_support PRIVATE VDT_BINARY_DIR="${CMAKE_BINARY_DIR}" VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vdt_target_defaults(vdt_test_support)
