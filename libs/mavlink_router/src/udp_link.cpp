#include "vdt/mavlink_router/udp_link.hpp"

#include <utility>

#include "vdt/mavlink/parser.hpp"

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

UdpLink::UdpLink(EndpointConfig config)
    : config_(std::move(config)), socket_(bind_address(config_)), lock_(config_.peer_timeout) {}

std::optional<Ipv4Address> UdpLink::peer() const noexcept {
  if (config_.mode == EndpointMode::client) {
    return config_.address;
  }
  return lock_.peer();
}

LinkReceive UdpLink::receive(std::span<std::uint8_t> buffer, Clock::time_point now) {
  const ReceiveResult r = socket_.receive(buffer);
  LinkReceive out;
  if (r.status == IoStatus::would_block) {
    return out;
  }
  if (r.status == IoStatus::failed) {
    ++stats_.rx_errors;
    out.status = LinkReceive::Status::failed;
    // An oversize datagram has been consumed, so keep draining; a socket error would only repeat.
    out.taken = r.size > 0;
    return out;
  }
  out.taken = true;
  out.datagram.from = r.from;
  const auto bytes = buffer.first(r.size);
  if (!admit(r.from, bytes, now, out.datagram)) {
    ++stats_.rx_foreign;
    out.status = LinkReceive::Status::refused;
    return out;
  }
  ++stats_.rx_datagrams;
  stats_.rx_bytes += r.size;
  out.status = LinkReceive::Status::admitted;
  out.datagram.bytes = bytes;
  return out;
}

bool UdpLink::admit(const Ipv4Address& from, std::span<const std::uint8_t> datagram, Clock::time_point now,
                    LinkDatagram& out) {
  if (config_.mode == EndpointMode::client) {
    return from == config_.address || (config_.client_match_port_only && from.port == config_.address.port);
  }
  switch (lock_.admit(from, now, [&] { return mavlink::holds_checked_frame(datagram); })) {
    case PeerLock::Admit::peer:
      return true;
    case PeerLock::Admit::locked:
      ++stats_.peer_locks;
      out.peer_locked = true;
      out.peer_replaced = lock_.replaced();
      return true;
    case PeerLock::Admit::refused:
      return false;
  }
  return false;
}

SendOutcome UdpLink::send(const mavlink::Frame& frame) noexcept {
  if (!config_.filter.passes(frame.msgid())) {
    ++stats_.drop_filtered;
    return SendOutcome::filtered;
  }
  const auto to = peer();
  if (!to) {
    ++stats_.drop_no_peer;
    return SendOutcome::no_peer;
  }
  const SendResult r = socket_.send_to(frame.bytes(), *to);
  switch (r.status) {
    case IoStatus::done:
      ++stats_.tx_frames;
      stats_.tx_bytes += frame.size;
      return SendOutcome::sent;
    case IoStatus::would_block:
      ++stats_.drop_would_block;
      return SendOutcome::would_block;
    case IoStatus::failed:
      break;
  }
  ++stats_.tx_errors;
  return SendOutcome::failed;
}

}  // namespace vdt::mavlink_router
