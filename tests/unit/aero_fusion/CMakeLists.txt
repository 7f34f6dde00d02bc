vdt_add_test(test_aero_fusion SOURCES test_fusion.cpp DEPS vdt::aero_fusion vdt::config TIMEOUT 300)
add_dependencies(test_aero_fusion kp2_aerodb)
