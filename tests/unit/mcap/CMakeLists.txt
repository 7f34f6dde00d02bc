# Unit tests of vdt::mcap.
vdt_add_test(test_mcap_roundtrip SOURCES test_mcap_roundtrip.cpp DEPS vdt::mcap)
# Needs node + npm (skips without them); installs tests/interop/mcap/node_modules on its first run.
vdt_add_test(test_mcap_interop SOURCES test_mcap_interop.cpp DEPS vdt::mcap nlohmann_json::nlohmann_json
             LABELS "unit;interop" TIMEOUT 300)
vdt_add_test(test_mcap_recover SOURCES test_mcap_recover.cpp DEPS vdt::mcap TIMEOUT 300)
vdt_add_test(test_mcap_errors SOURCES test_mcap_errors.cpp DEPS vdt::mcap)
vdt_add_test(test_mcap_rolling SOURCES test_mcap_rolling.cpp DEPS vdt::mcap)
