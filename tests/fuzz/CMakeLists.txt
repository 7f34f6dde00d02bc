# Fuzzing of vdt::mavlink's stream parser.
# Regular build: test_mavlink_fuzz_corpus, a deterministic 200k-input run of the same invariant checks.
# -DVDT_FUZZ=ON with clang (CMAKE_CXX_COMPILER=clang++): the libFuzzer binary mavlink_parser_fuzz.
option(VDT_FUZZ "Build libFuzzer targets (needs clang)" OFF)

add_library(vdt_mavlink_fuzz_check STATIC mavlink_parser_check.cpp)
target_link_libraries(vdt_mavlink_fuzz_check PUBLIC vdt::mavlink)
target_include_directories(vdt_mavlink_fuzz_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vdt_target_defaults(vdt_mavlink_fuzz_check)

vdt_add_test(test_mavlink_fuzz_corpus SOURCES test_mavlink_fuzz_corpus.cpp
             DEPS vdt_mavlink_fuzz_check LABELS "unit;fuzz" TIMEOUT 600)
target_include_directories(test_mavlink_fuzz_corpus PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/mavlink)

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
endif()
