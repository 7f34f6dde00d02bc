#include "vdt/mavlink/verifier.hpp"

#include <algorithm>

#include "vdt/mavlink/error.hpp"

namespace vdt::mavlink {

SignatureVerifier::SignatureVerifier(SigningKey key, SigningPolicy policy, UnixClock clock)
    : key_(std::move(key)), policy_(std::move(policy)), clock_(std::move(clock)) {
  if (!clock_) {
    throw MavlinkError("SignatureVerifier: no clock given");
  }
}

std::uint64_t SignatureVerifier::own_timestamp() const {
  return std::max(signing_timestamp_from_unix_us(clock_()), newest_accepted_);
}

std::optional<std::uint64_t> SignatureVerifier::last_timestamp(std::uint8_t sysid, std::uint8_t compid,
                                                               std::uint8_t link_id) const noexcept {
  for (std::size_t i = 0; i < stream_count_; ++i) {
    const Stream& s = streams_[i];
    if (s.sysid == sysid && s.compid == compid && s.link_id == link_id) {
      return s.last_timestamp;
    }
  }
  return std::nullopt;
}

SignatureCheck SignatureVerifier::check(const Frame& frame) {
  if (!frame.is_signed()) {
    if (!policy_.require_signed) {
      return SignatureCheck::unsigned_accepted;
    }
    const auto& allowed = policy_.unsigned_allowed;
    return std::find(allowed.begin(), allowed.end(), frame.msgid()) != allowed.end()
               ? SignatureCheck::unsigned_allowed
               : SignatureCheck::unsigned_rejected;
  }
  if (!signature_matches(key_, frame)) {
    return SignatureCheck::bad_signature;
  }
  const std::uint64_t ts = frame.signing_timestamp();
  const std::uint8_t sysid = frame.sysid();
  const std::uint8_t compid = frame.compid();
  const std::uint8_t link_id = frame.link_id();
  Stream* stream = nullptr;
  for (std::size_t i = 0; i < stream_count_; ++i) {
    Stream& s = streams_[i];
    if (s.sysid == sysid && s.compid == compid && s.link_id == link_id) {
      stream = &s;
      break;
    }
  }
  if (stream != nullptr) {
    if (ts <= stream->last_timestamp) {
      return SignatureCheck::replay;
    }
  } else {
    if (ts + kNewStreamMaxAgeTicks < own_timestamp()) {
      return SignatureCheck::stale_stream;
    }
    if (stream_count_ == streams_.size()) {
      return SignatureCheck::stream_table_full;
    }
    stream = &streams_[stream_count_++];
    stream->sysid = sysid;
    stream->compid = compid;
    stream->link_id = link_id;
  }
  stream->last_timestamp = ts;
  newest_accepted_ = std::max(newest_accepted_, ts);
  return SignatureCheck::accepted;
}

}  // namespace vdt::mavlink
