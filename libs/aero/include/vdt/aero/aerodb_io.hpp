#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "vdt/aero/aerodb.hpp"

// The AeroDB file format, "vdt-aerodb": JSON text, SI units, a SHA-256 checksum over a canonical binary
// serialization of the content (docs/AERODB.md specifies both, so other tools can write the files). Version 2
// adds a per-point variance beside the data of a table; a database without any is written as version 1, so
// files and checksums of version 1 stay valid.
namespace vdt::aero {

inline constexpr std::string_view kFormatName = "vdt-aerodb";
inline constexpr int kFormatVersion = 2;  // the newest version this code reads and writes
inline constexpr int kOldestFormatVersion = 1;

// The version a database is written in: 2 when a table carries a variance, else 1.
int format_version_of(const AeroDb& db) noexcept;

// The bytes the checksum covers: little-endian u64 counts and IEEE-754 f64 values, length-prefixed UTF-8
// strings, tables in canonical order. Independent of JSON formatting, key order and number spelling.
std::vector<std::uint8_t> canonical_bytes(const AeroDb& db);
std::string content_checksum(const AeroDb& db);  // lowercase hex SHA-256 of canonical_bytes

// JSON text of the database, checksum included. Numbers are written so that they read back bit for bit.
std::string serialize_aerodb(const AeroDb& db);
// `source` names the origin in error messages (a path, or a label for in-memory text).
AeroDb parse_aerodb(std::string_view text, const std::string& source);

// parse_aerodb, and the content checksum must equal `expected` ("sha256:<hex>" or the bare hex): for bytes that
// arrived from elsewhere (the bus) with a checksum announced beside them.
AeroDb parse_aerodb_verified(std::string_view text, const std::string& source, std::string_view expected);

AeroDb read_aerodb(const std::filesystem::path& path);
void write_aerodb(const AeroDb& db, const std::filesystem::path& path);

}  // namespace vdt::aero
