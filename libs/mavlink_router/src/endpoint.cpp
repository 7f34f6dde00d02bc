#include "vdt/mavlink_router/endpoint.hpp"

#include <utility>

namespace vdt::mavlink_router {
namespace {

// A client talks from an ephemeral port; on loopback it binds loopback too, so nothing listens outside.
Ipv4Address bind_address(const EndpointConfig& c) {
  if (c.mode == EndpointMode::server) {
    return c.address;
  }
  return c.address.is_loopback() ? loopback(0) : Ipv4Address{0, 0};
}

}  // namespace

mavlink::ParserConfig router_parser_config() {
  mavlink::ParserConfig p;
  p.deliver_unknown = true;
  p.reject_zero_source = true;  // 0 is broadcast: no frame can come from it, and it cannot be learned
  p.accept_v1 = true;
  return p;
}

Endpoint::Endpoint(EndpointConfig config)
    : config_(std::move(config)),
      socket_(bind_address(config_)),
      parser_(router_parser_config()),
      lock_(config_.peer_timeout) {}

std::optional<Ipv4Address> Endpoint::peer() const noexcept {
  if (config_.mode == EndpointMode::client) {
    return config_.address;
  }
  return lock_.peer();
}

bool Endpoint::admit(const Ipv4Address& from, std::span<const std::uint8_t> datagram, Clock::time_point now,
                     RxOutcome& out) {
  if (config_.mode == EndpointMode::client) {
    return from == config_.address;
  }
  switch (lock_.admit(from, now, [&] { return mavlink::holds_checked_frame(datagram); })) {
    case PeerLock::Admit::peer:
      return true;
    case PeerLock::Admit::locked:
      ++stats_.peer_locks;
      out.peer_replaced = lock_.replaced();
      return true;
    case PeerLock::Admit::refused:
      return false;
  }
  return false;
}

void Endpoint::send(const mavlink::Frame& frame) noexcept {
  if (!config_.filter.passes(frame.msgid())) {
    ++stats_.drop_filtered;
    return;
  }
  const auto to = peer();
  if (!to) {
    ++stats_.drop_no_peer;
    return;
  }
  const SendResult r = socket_.send_to(frame.bytes(), *to);
  switch (r.status) {
    case IoStatus::done:
      ++stats_.tx_frames;
      stats_.tx_bytes += frame.size;
      break;
    case IoStatus::would_block:
      ++stats_.drop_would_block;
      break;
    case IoStatus::failed:
      ++stats_.tx_errors;
      break;
  }
}

}  // namespace vdt::mavlink_router
