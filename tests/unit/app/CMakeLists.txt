# Unit tests of vdt::app (process basics): the pacer and the inbox.
vdt_add_test(test_pacer SOURCES test_pacer.cpp DEPS vdt::app)
vdt_add_test(test_inbox SOURCES test_inbox.cpp DEPS vdt::app)
