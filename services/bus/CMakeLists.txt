# The typed DDS bus shared by every service: participant from the profiles file, writers and readers on the
# topic catalog, QoS defined once.
vdt_add_library(vdt_bus
  SOURCES src/qos.cpp src/participant.cpp src/writer.cpp src/reader.cpp src/filtered_reader.cpp
  DEPS vdt::msg fastrtps)

# Programs find the profiles at ../share/vdt/dds_profiles.xml from their bin directory.
configure_file(${PROJECT_SOURCE_DIR}/config/dds/profiles.xml ${CMAKE_BINARY_DIR}/share/vdt/dds_profiles.xml COPYONLY)
