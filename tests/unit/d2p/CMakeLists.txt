vdt_add_test(test_d2p_shaper SOURCES test_d2p_shaper.cpp DEPS vdt::d2p)
vdt_add_test(test_d2p_command_client SOURCES test_d2p_command_client.cpp DEPS vdt::d2p)
vdt_add_test(test_d2p_link_monitor SOURCES test_d2p_link_monitor.cpp DEPS vdt::d2p)
vdt_add_test(test_d2p_engagement SOURCES test_d2p_engagement.cpp DEPS vdt::d2p)
