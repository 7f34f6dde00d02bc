# Unit tests live in tests/unit/<library>, tests with real processes in tests/integration.
add_subdirectory(support)
add_subdirectory(unit)
if(VDT_WITH_BUS)
  add_subdirectory(integration)
endif()
add_subdirectory(fuzz)
add_subdirectory(interop)
if(VDT_WITH_BUS)
  add_subdirectory(netns)     # network namespaces (root): the multi-host deployment, faults on the bus
  add_subdirectory(security)  # DDS Security: PKI, governance, permissions, intruders
endif()
