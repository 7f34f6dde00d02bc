# recorder: every catalog topic to MCAP. The library (vdt::recorder) holds what replay, export and the
# benchmark share: CDR helpers, topic patterns, config, and the queue + writer-thread recording.
vdt_add_library(vdt_recorder
  SOURCES src/glob.cpp src/config.cpp src/recording.cpp src/decode.cpp
  DEPS vdt::bus vdt::mcap vdt::config)
vdt_add_executable(recorder SOURCES src/main.cpp DEPS vdt::recorder vdt::runtime)
