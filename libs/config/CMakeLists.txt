vdt_add_library(vdt_config SOURCES src/config.cpp DEPS yaml-cpp)
