# vdt::mcap — MCAP recording files (writer, reader, crash recovery). Knows nothing of DDS: the recorder
# service hands it schemas, channels and serialized messages.
vdt_add_library(vdt_mcap
  SOURCES
    src/error.cpp
    src/crc32.cpp
    src/record_codec.cpp
    src/compression.cpp
    src/file_io.cpp
    src/chunk_codec.cpp
    src/writer.cpp
    src/rolling_writer.cpp
    src/reader.cpp
    src/recover.cpp
  PRIVATE_DEPS
    PkgConfig::ZSTD
    PkgConfig::LZ4
)
