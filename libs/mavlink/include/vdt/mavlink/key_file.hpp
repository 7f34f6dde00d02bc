#pragma once

// Signing key files: one line of 64 hex digits, readable and writable by the owner only (mode 600). The one
// place where a key is turned into text, and only to go into such a file.

#include <filesystem>

#include "vdt/mavlink/signing.hpp"

namespace vdt::mavlink {

// Reads a key file. Throws MavlinkError naming the file when it cannot be read, when group or others have any
// permission on it (chmod 600), or when its first word is not 64 hex digits (the message never holds the key).
SigningKey read_key_file(const std::filesystem::path& file);

// Writes `key` to `file` atomically (a temporary created with mode 600 in the same folder, flushed, then
// renamed over the file), so a crash leaves the old key or the new one, never half a key or a readable one.
void write_key_file(const std::filesystem::path& file, const SigningKey& key);

// 32 bytes from the kernel's random source (getrandom). Throws MavlinkError if it fails.
SigningKey random_key();

// True for the all-zero key, which SETUP_SIGNING uses to turn signing off.
bool is_zero(const SigningKey& key) noexcept;

}  // namespace vdt::mavlink
