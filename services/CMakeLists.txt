# The processes of AAM-VDT and the bus glue they share.
add_subdirectory(bus)
add_subdirectory(runtime)
add_subdirectory(vdt)
add_subdirectory(recorder)
add_subdirectory(aerodb-service)
add_subdirectory(mavlink-router)
add_subdirectory(vehicle-sim)
add_subdirectory(flight-dynamics)
