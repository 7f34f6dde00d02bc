vdt_add_test(test_hash_sha256 SOURCES test_hash_sha256.cpp DEPS vdt::hash)
