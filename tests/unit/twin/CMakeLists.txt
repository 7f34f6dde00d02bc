vdt_add_test(test_twin_fleet SOURCES test_fleet.cpp DEPS vdt::twin TIMEOUT 180)
add_dependencies(test_twin_fleet kp2_aerodb)
