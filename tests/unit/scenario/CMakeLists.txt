# The scenario's link model (services/scenario/src), which needs neither the bus nor sockets.
vdt_add_test(test_loss_process SOURCES test_loss_process.cpp)
target_include_directories(test_loss_process PRIVATE ${PROJECT_SOURCE_DIR}/services/scenario/src)
