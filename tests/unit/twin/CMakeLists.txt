vdt_add_test(test_twin_fleet SOURCES test_fleet.cpp DEPS vdt::twin TIMEOUT 180)
add_dependencies(test_twin_fleet kp2_aerodb)
vdt_add_test(test_twin_fleet_scheduler SOURCES test_fleet_scheduler.cpp DEPS vdt::twin TIMEOUT 120)
add_dependencies(test_twin_fleet_scheduler kp2_aerodb)
