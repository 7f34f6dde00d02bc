# Unit tests of vdt::app (process basics).
vdt_add_test(test_pacer SOURCES test_pacer.cpp DEPS vdt::app)
