# vdt::plot — line charts to PNG (OpenCV drawing) for flight and scenario reports. No DDS.
vdt_add_library(vdt_plot SOURCES src/ticks.cpp src/chart.cpp PRIVATE_DEPS ${OpenCV_LIBS})
target_include_directories(vdt_plot SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
