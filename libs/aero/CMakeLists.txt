# AeroDB: coefficient tables, their buildup and file format (docs/AERODB.md), plus the KP-2 database generator.
vdt_add_library(vdt_aero
  SOURCES
    src/error.cpp
    src/schema.cpp
    src/pchip.cpp
    src/table.cpp
    src/aerodb.cpp
    src/aerodb_io.cpp
    src/body_loads.cpp
  DEPS Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json vdt::hash)

add_subdirectory(generator)
