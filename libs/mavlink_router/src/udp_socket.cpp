#include "vdt/mavlink_router/udp_socket.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "vdt/mavlink_router/error.hpp"

namespace vdt::mavlink_router {
namespace {

sockaddr_in to_sockaddr(const Ipv4Address& a) noexcept {
  sockaddr_in s{};
  s.sin_family = AF_INET;
  s.sin_addr.s_addr = htonl(a.ip);
  s.sin_port = htons(a.port);
  return s;
}

Ipv4Address from_sockaddr(const sockaddr_in& s) noexcept {
  return {ntohl(s.sin_addr.s_addr), ntohs(s.sin_port)};
}

}  // namespace

SocketError::SocketError(const std::string& operation, const std::string& address, int error_number)
    : RouterError("UDP " + operation + " " + address + ": " + std::strerror(error_number)),
      errno_(error_number) {}

UdpSocket::UdpSocket(const Ipv4Address& local) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    throw SocketError("socket", to_string(local), errno);
  }
  const sockaddr_in addr = to_sockaddr(local);
  // sockaddr_in -> sockaddr is how the sockets API is typed; there is no cast-free spelling.
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int e = errno;
    close();
    throw SocketError("bind", to_string(local), e);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof bound;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len) != 0) {
    const int e = errno;
    close();
    throw SocketError("getsockname", to_string(local), e);
  }
  local_ = from_sockaddr(bound);
}

UdpSocket::~UdpSocket() {
  close();
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)), local_(other.local_) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    local_ = other.local_;
  }
  return *this;
}

void UdpSocket::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

ReceiveResult UdpSocket::receive(std::span<std::uint8_t> buffer) noexcept {
  sockaddr_in from{};
  socklen_t len = sizeof from;
  // MSG_TRUNC makes recvfrom return the datagram's real length, so a cut datagram is detected.
  const ssize_t n =
      ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
  if (n < 0) {
    const int e = errno;
    if (e == EAGAIN || e == EWOULDBLOCK || e == EINTR) {
      return {IoStatus::would_block, 0, {}, 0};
    }
    return {IoStatus::failed, 0, {}, e};
  }
  const auto size = static_cast<std::size_t>(n);
  if (size > buffer.size()) {
    return {IoStatus::failed, size, from_sockaddr(from), EMSGSIZE};
  }
  return {IoStatus::done, size, from_sockaddr(from), 0};
}

SendResult UdpSocket::send_to(std::span<const std::uint8_t> datagram, const Ipv4Address& to) noexcept {
  const sockaddr_in addr = to_sockaddr(to);
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&addr), sizeof addr);
  if (n < 0) {
    const int e = errno;
    if (e == EAGAIN || e == EWOULDBLOCK || e == ENOBUFS) {
      return {IoStatus::would_block, 0};
    }
    return {IoStatus::failed, e};
  }
  return {IoStatus::done, 0};
}

bool UdpSocket::wait_readable(std::chrono::milliseconds timeout) const noexcept {
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(timeout.count())) > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace vdt::mavlink_router
