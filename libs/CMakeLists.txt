# Domain libraries: none of them knows DDS. Each is a CMake target vdt::<name>.
add_subdirectory(config)
add_subdirectory(app)
add_subdirectory(dynamics)
add_subdirectory(mavlink)
add_subdirectory(mcap)
add_subdirectory(propulsion)
add_subdirectory(aero)
