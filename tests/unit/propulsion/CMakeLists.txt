vdt_add_test(test_propulsion_thrust SOURCES test_propulsion_spline.cpp test_propulsion_thrust_curve.cpp
             DEPS vdt::propulsion)
vdt_add_test(test_propulsion_actuators SOURCES test_propulsion_tilt_actuator.cpp test_propulsion_surfaces.cpp
             DEPS vdt::propulsion)
vdt_add_test(test_propulsion_power SOURCES test_propulsion_motor.cpp test_propulsion_battery.cpp
             DEPS vdt::propulsion)
vdt_add_test(test_propulsion_system SOURCES test_propulsion_system.cpp test_propulsion_hover.cpp
             DEPS vdt::propulsion)
vdt_add_test(test_propulsion_params SOURCES test_propulsion_params.cpp DEPS vdt::propulsion)
