# Benchmarks: each prints its figure beside a baseline measured in the same run.
add_subdirectory(dynamics)
add_subdirectory(mcap)
add_subdirectory(aero)
if(VDT_WITH_BUS)
  add_subdirectory(bus)
endif()
add_subdirectory(mavlink)
add_subdirectory(vehicle)
