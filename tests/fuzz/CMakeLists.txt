# Fuzzing of every parser a stranger can feed (docs/FUZZING.md): vdt::mavlink's stream parser, the MCAP reader,
# `vdt recover`, the AeroDB reader, the YAML configuration loader and the scenario file.
# Regular build: test_mavlink_fuzz_corpus and test_parser_fuzz_corpus, deterministic runs of the invariant checks.
# -DVDT_FUZZ=ON with clang (CMAKE_CXX_COMPILER=clang++): the libFuzzer binaries in <build>/fuzz.
option(VDT_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_library(vdt_mavlink_fuzz_check STATIC mavlink_parser_check.cpp)
target_link_libraries(vdt_mavlink_fuzz_check PUBLIC vdt::mavlink)
target_include_directories(vdt_mavlink_fuzz_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vdt_target_defaults(vdt_mavlink_fuzz_check)

vdt_add_test(test_mavlink_fuzz_corpus SOURCES test_mavlink_fuzz_corpus.cpp
             DEPS vdt_mavlink_fuzz_check LABELS "unit;fuzz" TIMEOUT 600)
target_include_directories(test_mavlink_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/mavlink)

# The other parsers' checks. The scenario file's reader lives in the vdt-scenario program's sources.
add_library(vdt_parser_fuzz_check STATIC parser_checks.cpp ${PROJECT_SOURCE_DIR}/services/scenario/src/scenario_config.cpp)
target_link_libraries(vdt_parser_fuzz_check PUBLIC vdt::mcap vdt::aero vdt::config)
target_include_directories(vdt_parser_fuzz_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/services/scenario/src)
vdt_target_defaults(vdt_parser_fuzz_check)

vdt_add_test(test_parser_fuzz_corpus SOURCES test_parser_fuzz_corpus.cpp ${PROJECT_SOURCE_DIR}/tests/unit/aero/aero_test_db.cpp
             DEPS vdt_parser_fuzz_check LABELS "unit;fuzz" TIMEOUT 600)
target_include_directories(test_parser_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/aero)

if(VDT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "VDT_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  target_compile_options(vdt_mavlink_fuzz_check PRIVATE -fsanitize=fuzzer-no-link,address)
  add_executable(mavlink_parser_fuzz mavlink_parser_fuzz.cpp)
  target_link_libraries(mavlink_parser_fuzz PRIVATE vdt_mavlink_fuzz_check)
  target_compile_options(mavlink_parser_fuzz PRIVATE -fsanitize=fuzzer,address)
  target_link_options(mavlink_parser_fuzz PRIVATE -fsanitize=fuzzer,address)
  set_target_properties(mavlink_parser_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  vdt_target_defaults(mavlink_parser_fuzz)
  # Coverage guidance inside the parsers themselves, not only in the checks.
  foreach(lib vdt_parser_fuzz_check vdt_mcap vdt_aero vdt_config)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address)
  endforeach()
  foreach(check mcap_reader mcap_recover aerodb yaml_config scenario_file)
    add_executable(${check}_fuzz parser_fuzz.cpp)
    target_compile_definitions(${check}_fuzz PRIVATE VDT_FUZZ_CHECK=check_${check})
    target_link_libraries(${check}_fuzz PRIVATE vdt_parser_fuzz_check)
    target_compile_options(${check}_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_options(${check}_fuzz PRIVATE -fsanitize=fuzzer,address)
    set_target_properties(${check}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    vdt_target_defaults(${check}_fuzz)
  endforeach()
endif()
