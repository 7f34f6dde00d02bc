#pragma once

// The router's I/O loop: every endpoint's socket in one epoll set; each datagram that arrives is parsed, each
// frame routed (Router) and sent to its destinations, all on the calling thread. After construction nothing
// on this path allocates: the receive buffer, the routing table and the epoll event array are sized once.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <sys/epoll.h>

#include "vdt/mavlink_router/config.hpp"
#include "vdt/mavlink_router/endpoint.hpp"
#include "vdt/mavlink_router/router.hpp"

namespace vdt::mavlink_router {

// Owns an epoll file descriptor.
class Epoll {
 public:
  Epoll();  // throws SocketError
  ~Epoll();
  Epoll(const Epoll&) = delete;
  Epoll& operator=(const Epoll&) = delete;
  void add_readable(int fd, std::uint32_t tag);
  // Ready events into `events`; 0 on timeout or EINTR.
  std::size_t wait(std::span<epoll_event> events, std::chrono::milliseconds timeout) noexcept;

 private:
  int fd_ = -1;
};

class UdpRouter {
 public:
  using Clock = std::chrono::steady_clock;
  // Largest datagram per socket read (one UDP datagram can be at most 65507 bytes of payload on IPv4).
  static constexpr std::size_t kReceiveBuffer = 65536;
  // Datagrams read from one socket per wake-up, so a flooding endpoint cannot starve the others.
  static constexpr std::size_t kBurst = kReceiveBurst;

  // Opens every endpoint's socket; throws SocketError (naming the address) or RouterError.
  explicit UdpRouter(const RouterConfig& config);

  // Waits up to `timeout` for datagrams, then forwards everything waiting (up to kBurst per endpoint).
  // Returns the number of datagrams taken off the sockets.
  std::size_t poll(std::chrono::milliseconds timeout);

  [[nodiscard]] std::size_t endpoint_count() const noexcept { return endpoints_.size(); }
  [[nodiscard]] const Endpoint& endpoint(std::size_t index) const { return endpoints_.at(index); }
  // Throws RouterError for an unknown name.
  [[nodiscard]] const Endpoint& endpoint(std::string_view name) const;
  [[nodiscard]] const Router& router() const noexcept { return router_; }

 private:
  std::size_t drain(std::size_t index, Clock::time_point now);

  std::vector<Endpoint> endpoints_;
  Router router_;
  Epoll epoll_;
  std::vector<std::uint8_t> buffer_;
  std::array<epoll_event, kMaxEndpoints> events_{};
};

}  // namespace vdt::mavlink_router
