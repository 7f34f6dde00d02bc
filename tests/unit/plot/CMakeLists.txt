vdt_add_test(test_plot_chart SOURCES test_plot_chart.cpp DEPS vdt::plot ${OpenCV_LIBS})
target_include_directories(test_plot_chart SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
