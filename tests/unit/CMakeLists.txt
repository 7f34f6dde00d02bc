# One subdirectory per library under libs/.
add_subdirectory(mcap)
add_subdirectory(dynamics)
add_subdirectory(mavlink)
add_subdirectory(propulsion)
