#pragma once

// One UDP endpoint of the router: its socket, its stream parser (router mode: unknown ids delivered
// unchecked), its peer and its counters. Server mode binds the configured address and replies to the locked
// peer (PeerLock); client mode binds an ephemeral local port and talks to the configured address only.

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/parser.hpp"
#include "vdt/mavlink_router/config.hpp"
#include "vdt/mavlink_router/endpoint_stats.hpp"
#include "vdt/mavlink_router/peer_lock.hpp"
#include "vdt/mavlink_router/udp_socket.hpp"

namespace vdt::mavlink_router {

// The parser settings of a router endpoint: forward what it cannot check, drop what is invalid.
mavlink::ParserConfig router_parser_config();

struct RxOutcome {
  bool datagram = false;       // a datagram was taken off the socket (false: nothing waiting, or an error)
  bool peer_replaced = false;  // a server endpoint locked onto a new peer in place of a timed-out one
};

class Endpoint {
 public:
  using Clock = std::chrono::steady_clock;

  // Opens and binds the socket; throws SocketError naming the endpoint's address.
  explicit Endpoint(EndpointConfig config);

  // Takes one datagram off the socket into `buffer` and calls sink(const Frame&) for each frame in it.
  // When a server endpoint's datagram replaces a timed-out peer, on_peer_replaced() runs first, before the
  // new peer's frames are seen (so the router can forget what lived behind the old one).
  template <class OnPeerReplaced, class Sink>
  RxOutcome receive(std::span<std::uint8_t> buffer, Clock::time_point now, OnPeerReplaced&& on_peer_replaced,
                    Sink&& sink) {
    const ReceiveResult r = socket_.receive(buffer);
    if (r.status == IoStatus::would_block) {
      return {};
    }
    if (r.status == IoStatus::failed) {
      ++stats_.rx_errors;
      // An oversize datagram has been consumed, so keep draining; a socket error would only repeat.
      return {r.size > 0, false};
    }
    RxOutcome out{true, false};
    if (!admit(r.from, buffer.first(r.size), now, out)) {
      ++stats_.rx_foreign;
      return out;
    }
    if (out.peer_replaced) {
      on_peer_replaced();
    }
    ++stats_.rx_datagrams;
    stats_.rx_bytes += r.size;
    parser_.feed_datagram(buffer.first(r.size), sink);
    return out;
  }

  template <class Sink>
  RxOutcome receive(std::span<std::uint8_t> buffer, Clock::time_point now, Sink&& sink) {
    return receive(
        buffer, now, [] {}, sink);
  }

  // Sends one frame as one datagram to the peer, unless the filter refuses it or there is no peer yet.
  void send(const mavlink::Frame& frame) noexcept;

  [[nodiscard]] const EndpointConfig& config() const noexcept { return config_; }
  [[nodiscard]] const std::string& name() const noexcept { return config_.name; }
  [[nodiscard]] int fd() const noexcept { return socket_.fd(); }
  [[nodiscard]] const Ipv4Address& local_address() const noexcept { return socket_.local_address(); }
  // Where frames go: the configured address (client) or the locked peer (server; nullopt before the first).
  [[nodiscard]] std::optional<Ipv4Address> peer() const noexcept;
  [[nodiscard]] const EndpointStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const mavlink::ParserStats& parser_stats() const noexcept { return parser_.stats(); }

 private:
  bool admit(const Ipv4Address& from, std::span<const std::uint8_t> datagram, Clock::time_point now, RxOutcome& out);

  EndpointConfig config_;
  UdpSocket socket_;
  mavlink::StreamParser parser_;
  PeerLock lock_;
  EndpointStats stats_;
};

}  // namespace vdt::mavlink_router
