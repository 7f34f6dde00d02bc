#pragma once
// The aircraft's MAVLink signing key as PX4 keeps it: in a file on the vehicle, readable by its owner only,
// replaced by SETUP_SIGNING received on a trusted link (PX4: USB). Every link of one vehicle shares one
// store; a node notices a new key by its generation.
#include <cstdint>
#include <filesystem>
#include <optional>

#include "vdt/mavlink/signing.hpp"

namespace vdt::px4sim {

class SigningKeyStore {
 public:
  // An existing file is read (mavlink::read_key_file: mode 600, 64 hex digits; throws MavlinkError naming
  // the file otherwise); a missing file means "not provisioned yet".
  explicit SigningKeyStore(std::filesystem::path file);

  [[nodiscard]] const std::optional<mavlink::SigningKey>& key() const noexcept { return key_; }
  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  // The signing timestamp SETUP_SIGNING asked to start from (0 for a key read from the file).
  [[nodiscard]] std::uint64_t initial_timestamp() const noexcept { return initial_timestamp_; }
  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }

  // Stores the key to the file (atomically, mode 600) and then adopts it; the all-zero key removes the file
  // and turns signing off. Throws MavlinkError if the file cannot be written: the old key stays in force.
  void provision(const mavlink::SigningKey& key, std::uint64_t initial_timestamp);

 private:
  std::filesystem::path file_;
  std::optional<mavlink::SigningKey> key_;
  std::uint64_t generation_ = 0;
  std::uint64_t initial_timestamp_ = 0;
};

}  // namespace vdt::px4sim
