# Tests that start real processes on a real DDS bus and real UDP sockets.
add_executable(runtime_probe runtime_probe.cpp)
target_link_libraries(runtime_probe PRIVATE vdt::runtime)
set_target_properties(runtime_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
vdt_target_defaults(runtime_probe)

vdt_add_test(test_runtime_processes SOURCES test_runtime_processes.cpp
  DEPS vdt::bus vdt::test_support LABELS integration TIMEOUT 300)
add_dependencies(test_runtime_processes runtime_probe vdt)

vdt_add_test(test_aerodb_service SOURCES test_aerodb_service.cpp
  DEPS vdt::bus vdt::aero vdt::test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
add_dependencies(test_aerodb_service aerodb-service kp2_aerodb)

# Recorder: the DDS-free pipeline, then real recorder / vdt processes on a real bus (record, kill -9 + recover,
# replay timing, export, report, bad config), with the independent npm MCAP reader when node is present.
vdt_add_test(test_recorder_pipeline SOURCES test_recorder_pipeline.cpp DEPS vdt::recorder)
vdt_add_test(test_recorder SOURCES test_recorder.cpp
  DEPS vdt::recorder vdt::test_support PkgConfig::SQLITE3 ${OpenCV_LIBS} LABELS "integration;interop" TIMEOUT 600)
target_include_directories(test_recorder SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_recorder recorder vdt)

# mavlink-router as a real process with fake UDP peers on 127.0.0.1 (no DDS; ports chosen by the kernel).
vdt_add_test(test_mavlink_router_process SOURCES test_mavlink_router.cpp
  DEPS vdt::mavlink_router vdt::test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
add_dependencies(test_mavlink_router_process mavlink-router)

# vehicle-sim as a real process (MAVLink over UDP only, no DDS) driven by a test-side MAVLink client.
vdt_add_test(test_vehicle_sim SOURCES test_vehicle_sim.cpp
  DEPS vdt::mavlink vdt::mavlink_router vdt::test_support LABELS integration TIMEOUT 120)
add_dependencies(test_vehicle_sim vehicle-sim kp2_aerodb)

# Several aircraft in one vehicle-sim (PX4 multi-vehicle SITL instance offsets, a shared link), each driven by
# its own test-side MAVLink client over loopback UDP: own sysid, port, spawn point, Offboard state and failsafe.
vdt_add_test(test_vehicle_sim_fleet SOURCES test_vehicle_sim_fleet.cpp
  DEPS vdt::mavlink vdt::mavlink_router vdt::test_support LABELS integration TIMEOUT 120)
add_dependencies(test_vehicle_sim_fleet vehicle-sim kp2_aerodb)

# A ground station (node-mavlink, tests/interop/mavlink/gcs.js) on vehicle-sim's GCS link and through
# mavlink-router's GCS endpoint, beside an offboard client.
if(VDT_NODE_EXECUTABLE AND VDT_NPM_EXECUTABLE)
  vdt_add_test(test_vehicle_sim_gcs SOURCES test_vehicle_sim_gcs.cpp
    DEPS vdt::mavlink vdt::mavlink_router vdt::px4sim vdt::test_support nlohmann_json::nlohmann_json
    LABELS "integration;interop" TIMEOUT 300)
  target_compile_definitions(test_vehicle_sim_gcs PRIVATE VDT_NODE_EXECUTABLE="${VDT_NODE_EXECUTABLE}")
  add_dependencies(test_vehicle_sim_gcs vehicle-sim mavlink-router kp2_aerodb)
  set_tests_properties(test_vehicle_sim_gcs PROPERTIES FIXTURES_REQUIRED mavlink_npm)
endif()

vdt_add_test(test_flight_dynamics SOURCES test_flight_dynamics.cpp
  DEPS vdt::bus vdt::aero vdt::test_support LABELS integration TIMEOUT 240)
add_dependencies(test_flight_dynamics flight-dynamics aerodb-service kp2_aerodb vdt)

# d2p-gateway as a real process: the test plays the twin (VehicleState 100 Hz, ServiceHealth) on its DDS domain
# and a scripted PX4 on a loopback UDP socket whose kernel-chosen port goes into a temporary config.
vdt_add_test(test_d2p_gateway SOURCES test_d2p_gateway.cpp
  DEPS vdt::bus vdt::mavlink vdt::mavlink_router vdt::test_support LABELS integration TIMEOUT 180)
add_dependencies(test_d2p_gateway d2p-gateway)

# The tele-operation scenario end to end: vdt-scenario with every part as a real process (docs/SCENARIO.md);
# four runs (the square, the twin killed, the link cut, bad files), about 100 s here.
vdt_add_test(test_scenario SOURCES test_scenario.cpp
  DEPS vdt::test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 600)
add_dependencies(test_scenario vdt-scenario kp2_aerodb)
# Five real-time processes: run it alone so that a parallel test does not starve the twin on a 2-core machine.
set_tests_properties(test_scenario PROPERTIES RUN_SERIAL TRUE)

# The fleet scenario end to end: four vehicles through one vehicle-sim, flight-dynamics and d2p-gateway, the
# recorder and the renderer, with a link fault aimed at one vehicle and judged per vehicle (about 2 minutes).
vdt_add_test(test_scenario_fleet SOURCES test_scenario_fleet.cpp
  DEPS vdt::test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 400)
add_dependencies(test_scenario_fleet vdt-scenario vr-renderer kp2_aerodb)
set_tests_properties(test_scenario_fleet PROPERTIES RUN_SERIAL TRUE)

# surrogate-trainer as a real process: a training request over the bus, its progress seen by an observer.
vdt_add_test(test_surrogate_trainer SOURCES test_surrogate_trainer.cpp
  DEPS vdt::bus vdt::aero vdt::test_support LABELS integration TIMEOUT 300)
add_dependencies(test_surrogate_trainer surrogate-trainer kp2_aerodb)

# vr-renderer and console as real processes (docs/VR_CONSOLE.md): the test plays the twin on its DDS domain and
# talks to them over real HTTP / WebSocket on 127.0.0.1 (Boost.Beast clients in web_client.hpp).
vdt_add_test(test_vr_renderer SOURCES test_vr_renderer.cpp
  DEPS vdt::bus vdt::render vdt::test_support Boost::headers nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
add_dependencies(test_vr_renderer vr-renderer)
vdt_add_test(test_console SOURCES test_console.cpp
  DEPS vdt::bus vdt::test_support Boost::headers nlohmann_json::nlohmann_json LABELS integration TIMEOUT 180)
add_dependencies(test_console console)

# The console in headless Chromium through puppeteer-core (tests/browser); a fixture installs the pinned npm
# packages (puppeteer-core, IWER) when tests/browser/node_modules is missing.
find_program(VDT_NODE_EXECUTABLE node)
find_program(VDT_NPM_EXECUTABLE npm)
if(VDT_NODE_EXECUTABLE AND VDT_NPM_EXECUTABLE)
  vdt_add_test(test_console_browser SOURCES test_console_browser.cpp
    DEPS vdt::bus vdt::test_support Boost::headers nlohmann_json::nlohmann_json LABELS "integration;browser" TIMEOUT 240)
  target_compile_definitions(test_console_browser PRIVATE VDT_NODE_EXECUTABLE="${VDT_NODE_EXECUTABLE}")
  add_dependencies(test_console_browser console vr-renderer)
  add_test(NAME test_console_browser_npm
           COMMAND ${CMAKE_COMMAND} -DNPM=${VDT_NPM_EXECUTABLE} -DDIR=${PROJECT_SOURCE_DIR}/tests/browser
                   -P ${PROJECT_SOURCE_DIR}/tests/browser/ensure_node_modules.cmake)
  set_tests_properties(test_console_browser_npm PROPERTIES FIXTURES_SETUP browser_npm TIMEOUT 600 LABELS "integration;browser")
  # Chromium and llvmpipe take both cores for half a minute: alone, so that timing tests beside it are not starved.
  set_tests_properties(test_console_browser PROPERTIES FIXTURES_REQUIRED browser_npm RUN_SERIAL TRUE)
else()
  message(WARNING "node/npm not found: test_console_browser (the console in headless Chromium) is not built")
endif()

# A fleet of twins on a real bus (docs/FLEET.md): flight-dynamics flies many twins over worker threads on the
# 100 Hz grid; a content-filtered reader (and vdt echo --vehicle) receives only the vehicles it asks for.
vdt_add_test(test_fleet_twins SOURCES test_fleet_twins.cpp
  DEPS vdt::bus vdt::test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 120)
add_dependencies(test_fleet_twins flight-dynamics kp2_aerodb vdt)

# MAVLink 2 signing end to end: an aircraft provisioned by `vdt signing` over its trusted link, a stranger on
# the radio link who moves nothing, and the gateway counting the rejected frames in LinkStatus and Events.
vdt_add_test(test_signing_link SOURCES test_signing_link.cpp
  DEPS vdt::bus vdt::mavlink vdt::mavlink_router vdt::test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 180)
add_dependencies(test_signing_link vehicle-sim d2p-gateway vdt kp2_aerodb)

# The Debian package (cpack -G DEB) checked from outside by deploy/check-deb.sh: control fields, the file list,
# no path into the source or build tree, the units' paths written in, the programs run from the extracted tree
# with their installed configs. About a minute; needs the programs built.
find_program(VDT_DPKG_DEB dpkg-deb)
if(VDT_DPKG_DEB)
  add_test(NAME test_debian_package COMMAND ${PROJECT_SOURCE_DIR}/deploy/check-deb.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(test_debian_package PROPERTIES LABELS "integration;package" TIMEOUT 600 RUN_SERIAL TRUE)
endif()
