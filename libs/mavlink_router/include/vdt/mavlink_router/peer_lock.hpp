#pragma once

// A server endpoint's peer, in the manner of PX4's UDP link: the first sender is locked onto and every reply
// goes there. Datagrams from anyone else are refused while the peer is alive, so a second program on the
// port cannot take over a vehicle link by sending once. A peer silent for `timeout` is considered gone: the
// next sender (the same one after a restart, or a new one) takes the lock. Until then replies still go to
// the old peer, which may only be quiet. Only a sender that speaks MAVLink can take the lock: on a host that
// also runs DDS, discovery datagrams reach ephemeral UDP ports (Fast DDS probes maxInitialPeersRange ports per
// domain), and such a stray datagram must not capture a vehicle link.

#include <chrono>
#include <cstdint>
#include <optional>

#include "vdt/mavlink_router/address.hpp"

namespace vdt::mavlink_router {

class PeerLock {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Admit : std::uint8_t {
    peer,     // from the locked peer
    locked,   // no peer, or the old one timed out: this sender is the peer now
    refused,  // from someone else while the peer is alive
  };

  explicit PeerLock(std::chrono::nanoseconds timeout) noexcept : timeout_(timeout) {}

  // `speaks_mavlink()` (bool) is asked only when `from` would take the lock, so the check costs nothing on
  // the peer's own traffic (mavlink::holds_checked_frame on the datagram, normally).
  template <class SpeaksMavlink>
  Admit admit(const Ipv4Address& from, Clock::time_point now, SpeaksMavlink&& speaks_mavlink) {
    if (peer_ && *peer_ == from) {
      last_heard_ = now;
      return Admit::peer;
    }
    if ((peer_ && now - last_heard_ < timeout_) || !speaks_mavlink()) {
      return Admit::refused;
    }
    replaced_ = peer_.has_value();
    peer_ = from;
    last_heard_ = now;
    ++locks_;
    return Admit::locked;
  }

  [[nodiscard]] const std::optional<Ipv4Address>& peer() const noexcept { return peer_; }
  // Whether the last Admit::locked replaced an earlier peer (rather than being the first lock).
  [[nodiscard]] bool replaced() const noexcept { return replaced_; }
  [[nodiscard]] std::uint64_t locks() const noexcept { return locks_; }
  [[nodiscard]] std::chrono::nanoseconds timeout() const noexcept { return timeout_; }

 private:
  std::chrono::nanoseconds timeout_;
  std::optional<Ipv4Address> peer_;
  Clock::time_point last_heard_{};
  std::uint64_t locks_ = 0;
  bool replaced_ = false;
};

}  // namespace vdt::mavlink_router
