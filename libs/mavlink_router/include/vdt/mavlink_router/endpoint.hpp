#pragma once

// One UDP endpoint of the router: a UdpLink (socket, peer, filter, counters; server mode binds the configured
// address and replies to the locked peer, client mode talks to the configured address only) and its stream
// parser (router mode: unknown ids delivered unchecked).

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "vdt/mavlink/frame.hpp"
#include "vdt/mavlink/parser.hpp"
#include "vdt/mavlink_router/config.hpp"
#include "vdt/mavlink_router/endpoint_stats.hpp"
#include "vdt/mavlink_router/udp_link.hpp"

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
    const LinkReceive r = link_.receive(buffer, now);
    if (r.status != LinkReceive::Status::admitted) {
      return {r.taken, false};
    }
    if (r.datagram.peer_replaced) {
      on_peer_replaced();
    }
    parser_.feed_datagram(r.datagram.bytes, sink);
    return {true, r.datagram.peer_replaced};
  }

  template <class Sink>
  RxOutcome receive(std::span<std::uint8_t> buffer, Clock::time_point now, Sink&& sink) {
    return receive(
        buffer, now, [] {}, sink);
  }

  // Sends one frame as one datagram to the peer, unless the filter refuses it or there is no peer yet.
  void send(const mavlink::Frame& frame) noexcept { (void)link_.send(frame); }

  [[nodiscard]] const EndpointConfig& config() const noexcept { return link_.config(); }
  [[nodiscard]] const std::string& name() const noexcept { return link_.name(); }
  [[nodiscard]] int fd() const noexcept { return link_.fd(); }
  [[nodiscard]] const Ipv4Address& local_address() const noexcept { return link_.local_address(); }
  // Where frames go: the configured address (client) or the locked peer (server; nullopt before the first).
  [[nodiscard]] std::optional<Ipv4Address> peer() const noexcept { return link_.peer(); }
  [[nodiscard]] const EndpointStats& stats() const noexcept { return link_.stats(); }
  [[nodiscard]] const mavlink::ParserStats& parser_stats() const noexcept { return parser_.stats(); }

 private:
  UdpLink link_;
  mavlink::StreamParser parser_;
};

}  // namespace vdt::mavlink_router
