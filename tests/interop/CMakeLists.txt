# Cross-checks against independent implementations (other DDS vendors, other MAVLink and MCAP code).
add_subdirectory(cyclone)
