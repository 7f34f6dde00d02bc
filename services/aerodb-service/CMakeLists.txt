vdt_add_executable(aerodb-service
  SOURCES src/main.cpp src/catalog.cpp
  DEPS vdt::runtime vdt::aero)
