vdt_add_executable(kp2-trim SOURCES kp2_trim_main.cpp DEPS vdt::trim vdt::vehicle CLI11::CLI11)
