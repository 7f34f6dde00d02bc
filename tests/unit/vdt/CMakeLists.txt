# The vdt tool's pure parts (no terminal, no bus).
vdt_add_test(test_vdt_fly_keys SOURCES test_vdt_fly_keys.cpp ${PROJECT_SOURCE_DIR}/services/vdt/src/fly_keys.cpp DEPS vdt::msg)
target_include_directories(test_vdt_fly_keys PRIVATE ${PROJECT_SOURCE_DIR}/services/vdt/src)
vdt_add_test(test_vdt_report_heading SOURCES test_vdt_report_heading.cpp ${PROJECT_SOURCE_DIR}/services/vdt/src/heading_series.cpp DEPS vdt::msg)
target_include_directories(test_vdt_report_heading PRIVATE ${PROJECT_SOURCE_DIR}/services/vdt/src)
