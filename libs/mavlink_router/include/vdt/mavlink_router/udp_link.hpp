#pragma once

// One MAVLink link over UDP, below any parsing: the socket, who may send to it (client: the configured peer
// only; server: the first MAVLink speaker, PeerLock, as PX4's UDP link does), where replies go, the outgoing
// msg-id filter, bounded burst receive and the datagram and send counters. The router's Endpoint adds its
// stream parser to one; the gateway's aircraft channels and vehicle-sim's links parse with their own (signing,
// one parser per vehicle) and own one each, so source filtering and counting are written once.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink_router/config.hpp"
#include "vdt/mavlink_router/endpoint_stats.hpp"
#include "vdt/mavlink_router/peer_lock.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"

namespace vdt::mavlink_router {

// Datagrams read from one link per wake-up, so a flooding sender cannot starve the caller's other links.
inline constexpr std::size_t kReceiveBurst = 64;

// An admitted datagram: it lies in the caller's receive buffer and is valid until the next receive.
struct LinkDatagram {
  std::span<const std::uint8_t> bytes;
  Ipv4Address from{};
  bool peer_locked = false;    // server: this sender has just taken the lock (first peer, or a replacement)
  bool peer_replaced = false;  // server: ... in place of a peer that timed out
};

struct LinkReceive {
  enum class Status : std::uint8_t {
    none,      // nothing waiting
    admitted,  // `datagram` holds it
    refused,   // from a sender that is not the peer (counted as rx_foreign)
    failed,    // a receive error, or a datagram larger than the buffer (counted as rx_errors)
  };
  Status status = Status::none;
  bool taken = false;  // a datagram left the socket (keep draining); false: none waiting, or an error that repeats
  LinkDatagram datagram;
};

enum class SendOutcome : std::uint8_t { sent, filtered, no_peer, would_block, failed };

class UdpLink {
 public:
  using Clock = std::chrono::steady_clock;

  // Opens and binds the socket (server: `address`; client: an ephemeral port, on loopback when the peer is);
  // throws SocketError naming the address.
  explicit UdpLink(EndpointConfig config);

  LinkReceive receive(std::span<std::uint8_t> buffer, Clock::time_point now);

  // Everything waiting, at most `max_datagrams`: sink(const LinkDatagram&) for each admitted one. Returns the
  // datagrams taken off the socket (admitted or not).
  template <class Sink>
  std::size_t drain(std::span<std::uint8_t> buffer, Clock::time_point now, Sink&& sink,
                    std::size_t max_datagrams = kReceiveBurst) {
    std::size_t n = 0;
    for (; n < max_datagrams; ++n) {
      const LinkReceive r = receive(buffer, now);
      if (r.status == LinkReceive::Status::admitted) sink(r.datagram);
      if (!r.taken) break;
    }
    return n;
  }

  // One frame as one datagram to the peer, unless the filter refuses it or there is no peer yet. Never blocks.
  SendOutcome send(const mavlink::Frame& frame) noexcept;

  // poll(2) for readability, for a tool's own loop; services poll or epoll every link's fd() at once.
  [[nodiscard]] bool wait_readable(std::chrono::milliseconds timeout) const noexcept {
    return socket_.wait_readable(timeout);
  }

  [[nodiscard]] const EndpointConfig& config() const noexcept { return config_; }
  [[nodiscard]] const std::string& name() const noexcept { return config_.name; }
  [[nodiscard]] int fd() const noexcept { return socket_.fd(); }
  [[nodiscard]] const Ipv4Address& local_address() const noexcept { return socket_.local_address(); }
  // Where frames go: the configured address (client) or the locked peer (server; nullopt before the first).
  [[nodiscard]] std::optional<Ipv4Address> peer() const noexcept;
  [[nodiscard]] const EndpointStats& stats() const noexcept { return stats_; }

 private:
  bool admit(const Ipv4Address& from, std::span<const std::uint8_t> datagram, Clock::time_point now,
             LinkDatagram& out);

  EndpointConfig config_;
  UdpSocket socket_;
  PeerLock lock_;
  EndpointStats stats_;
};

}  // namespace vdt::mavlink_router
