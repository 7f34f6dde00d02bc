#pragma once

// A non-blocking IPv4 UDP socket that owns its file descriptor. Receive and send never block and never
// throw (the router's loop must survive a peer that vanished); only opening and binding throw SocketError.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

#include "vdt/mavlink_router/address.hpp"

namespace vdt::mavlink_router {

enum class IoStatus : std::uint8_t { done, would_block, failed };

struct ReceiveResult {
  IoStatus status = IoStatus::would_block;
  std::size_t size = 0;  // bytes of the datagram (done only)
  Ipv4Address from{};
  int error_number = 0;  // failed only
};

struct SendResult {
  IoStatus status = IoStatus::would_block;
  int error_number = 0;
};

class UdpSocket {
 public:
  // Binds to `local`; port 0 lets the kernel choose (see local_address()). Throws SocketError.
  explicit UdpSocket(const Ipv4Address& local);
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  [[nodiscard]] int fd() const noexcept { return fd_; }
  // The bound address, with the port the kernel picked when 0 was asked for.
  [[nodiscard]] const Ipv4Address& local_address() const noexcept { return local_; }

  // One datagram into `buffer`. A datagram longer than the buffer is reported with its full size and
  // status failed (EMSGSIZE), so a caller never parses a silently cut datagram.
  ReceiveResult receive(std::span<std::uint8_t> buffer) noexcept;
  SendResult send_to(std::span<const std::uint8_t> datagram, const Ipv4Address& to) noexcept;

  // poll(2) for readability; for tests, tools and benchmarks (the router uses epoll over all sockets).
  [[nodiscard]] bool wait_readable(std::chrono::milliseconds timeout) const noexcept;

 private:
  void close() noexcept;

  int fd_ = -1;
  Ipv4Address local_{};
};

}  // namespace vdt::mavlink_router
