# vdt::hash - SHA-256 (FIPS 180-4), shared by MAVLink signing and AeroDB checksums.
vdt_add_library(vdt_hash SOURCES src/sha256.cpp)
