# vdt::mavlink - MAVLink 2 codec: typed messages derived from definitions, framing, signing, stream parser.
vdt_add_library(vdt_mavlink
  SOURCES
    src/key_file.cpp
    src/log_frame.cpp
    src/parser.cpp
    src/parser_stats.cpp
    src/sender.cpp
    src/serialize.cpp
    src/signing.cpp
    src/verifier.cpp
  DEPS vdt::hash)

# Coverage instrumentation for the libFuzzer build (tests/fuzz); needs clang as the compiler.
if(VDT_FUZZ)
  target_compile_options(vdt_mavlink PRIVATE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  target_link_options(vdt_mavlink PUBLIC -fsanitize=address)
endif()
