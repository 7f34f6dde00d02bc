vdt_add_test(test_trim_kp2 SOURCES test_trim_kp2.cpp DEPS vdt::trim vdt::vehicle TIMEOUT 300)
vdt_add_test(test_trim_schedule SOURCES test_trim_schedule.cpp DEPS vdt::trim vdt::vehicle TIMEOUT 300)
