# DDS Security: the site's PKI (deploy/pki/make-pki.sh), legitimate participants and intruders, on loopback.
vdt_add_test(test_dds_security SOURCES test_dds_security.cpp DEPS vdt::faults nlohmann_json::nlohmann_json
             LABELS security TIMEOUT 300)
add_dependencies(test_dds_security vdt)
if(TARGET cyclone_observer)
  add_dependencies(test_dds_security cyclone_observer)  # the secured Cyclone observer
endif()
