# Unit tests live in tests/unit/<library>, tests with real processes in tests/integration.
add_subdirectory(support)
add_subdirectory(unit)
if(VDT_WITH_BUS)
  add_subdirectory(integration)
endif()
add_subdirectory(fuzz)
add_subdirectory(interop)
