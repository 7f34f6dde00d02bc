#include "vdt/px4sim/signing_store.hpp"

#include <system_error>
#include <utility>

#include "vdt/mavlink/error.hpp"
#include "vdt/mavlink/key_file.hpp"

namespace vdt::px4sim {

SigningKeyStore::SigningKeyStore(std::filesystem::path file) : file_(std::move(file)) {
  std::error_code ec;
  if (std::filesystem::exists(file_, ec)) key_ = mavlink::read_key_file(file_);
}

void SigningKeyStore::provision(const mavlink::SigningKey& key, std::uint64_t initial_timestamp) {
  if (mavlink::is_zero(key)) {
    std::error_code ec;
    std::filesystem::remove(file_, ec);
    if (ec) throw mavlink::MavlinkError(file_.string() + ": cannot remove the signing key file: " + ec.message());
    key_.reset();
  } else {
    mavlink::write_key_file(file_, key);
    key_ = key;
  }
  initial_timestamp_ = initial_timestamp;
  ++generation_;
}

}  // namespace vdt::px4sim
