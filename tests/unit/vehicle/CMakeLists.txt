vdt_add_test(test_vehicle_model SOURCES test_vehicle_model.cpp DEPS vdt::vehicle)
vdt_add_test(test_vehicle_parameters SOURCES test_vehicle_parameters.cpp DEPS vdt::vehicle)
vdt_add_test(test_vehicle_frames SOURCES test_vehicle_frames.cpp DEPS vdt::vehicle)
