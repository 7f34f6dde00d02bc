vdt_add_test(test_bus SOURCES test_bus.cpp DEPS vdt::bus vdt::test_support TIMEOUT 180)
vdt_add_test(test_messages SOURCES test_messages.cpp DEPS vdt::msg)
