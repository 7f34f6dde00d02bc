# One place for the compile settings every AAM-VDT target shares.
include(GNUInstallDirs)

function(vdt_target_defaults target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                           -Wold-style-cast -Wcast-align -Woverloaded-virtual)
  if(VDT_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# vdt_add_library(vdt_<x> SOURCES ... DEPS ...): a library under libs/ or services/ with include/ as its public
# headers, also known as vdt::<x>.
function(vdt_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} ${ARG_SOURCES})
  string(REGEX REPLACE "^vdt_" "" short_name ${name})
  add_library(vdt::${short_name} ALIAS ${name})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  vdt_target_defaults(${name})
endfunction()

# vdt_add_executable(name SOURCES ... DEPS ...): a program; it lands in build/bin.
function(vdt_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
  vdt_target_defaults(${name})
  # cmake --install: every program in bin/ (OPTIONAL: a program not built is skipped, see VdtInstall.cmake).
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} OPTIONAL)
endfunction()

# vdt_add_test(name SOURCES ... DEPS ... [LABELS ...] [TIMEOUT s]): a GoogleTest binary run by CTest.
function(vdt_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VDT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  vdt_target_defaults(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  # Each test binary gets a DDS domain of its own, so that tests running in parallel never see each other.
  get_property(domain GLOBAL PROPERTY VDT_NEXT_TEST_DOMAIN)
  if(NOT domain)
    set(domain 100)
  endif()
  math(EXPR next "${domain} + 1")
  if(next GREATER 232)
    message(FATAL_ERROR "more test binaries than DDS domains (100..232): group some tests")
  endif()
  set_property(GLOBAL PROPERTY VDT_NEXT_TEST_DOMAIN ${next})
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}"
                                          ENVIRONMENT "VDT_DOMAIN_ID=${domain}")
endfunction()

# vdt_add_bench(name SOURCES ... DEPS ...): a benchmark program under build/bench (never run by CTest).
function(vdt_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_compile_definitions(${name} PRIVATE VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             VDT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  vdt_target_defaults(${name})
endfunction()
