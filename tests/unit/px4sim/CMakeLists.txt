# vdt::px4sim: PX4's MAVLink-visible behaviour with a scripted autopilot and a fake clock (no sockets).
vdt_add_test(test_px4sim_commands SOURCES test_px4sim_commands.cpp DEPS vdt::px4sim)
vdt_add_test(test_px4sim_offboard SOURCES test_px4sim_offboard.cpp DEPS vdt::px4sim)
vdt_add_test(test_px4sim_signing SOURCES test_px4sim_signing.cpp DEPS vdt::px4sim)
vdt_add_test(test_px4sim_signing_setup SOURCES test_px4sim_signing_setup.cpp DEPS vdt::px4sim)
vdt_add_test(test_px4sim_parts SOURCES test_px4sim_parts.cpp DEPS vdt::px4sim)
vdt_add_test(test_px4sim_gcs SOURCES test_px4sim_gcs.cpp DEPS vdt::px4sim)
target_compile_definitions(test_px4sim_gcs PRIVATE VDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
