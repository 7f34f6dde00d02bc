#include "vdt/mavlink_router/udp_router.hpp"

#include <unistd.h>

#include <bit>
#include <cerrno>
#include <string>

#include "vdt/mavlink_router/error.hpp"

namespace vdt::mavlink_router {

Epoll::Epoll() : fd_(::epoll_create1(EPOLL_CLOEXEC)) {
  if (fd_ < 0) {
    throw SocketError("epoll_create1", "-", errno);
  }
}

Epoll::~Epoll() {
  ::close(fd_);
}

void Epoll::add_readable(int fd, std::uint32_t tag) {
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u32 = tag;
  if (::epoll_ctl(fd_, EPOLL_CTL_ADD, fd, &ev) != 0) {
    throw SocketError("epoll_ctl", "fd " + std::to_string(fd), errno);
  }
}

std::size_t Epoll::wait(std::span<epoll_event> events, std::chrono::milliseconds timeout) noexcept {
  const int n =
      ::epoll_wait(fd_, events.data(), static_cast<int>(events.size()), static_cast<int>(timeout.count()));
  return n > 0 ? static_cast<std::size_t>(n) : 0U;
}

namespace {
std::vector<Endpoint> open_endpoints(const RouterConfig& config) {
  if (config.endpoints.empty() || config.endpoints.size() > kMaxEndpoints) {
    throw RouterError("mavlink router: " + std::to_string(config.endpoints.size()) + " endpoints; 1 to " +
                      std::to_string(kMaxEndpoints) + " are supported");
  }
  std::vector<Endpoint> out;
  out.reserve(config.endpoints.size());
  for (const auto& c : config.endpoints) {
    try {
      out.emplace_back(c);
    } catch (const SocketError& e) {
      throw RouterError("endpoint '" + c.name + "': " + e.what());
    }
  }
  return out;
}
}  // namespace

UdpRouter::UdpRouter(const RouterConfig& config)
    : endpoints_(open_endpoints(config)), router_(endpoints_.size()), buffer_(kReceiveBuffer) {
  for (std::size_t i = 0; i < endpoints_.size(); ++i) {
    epoll_.add_readable(endpoints_[i].fd(), static_cast<std::uint32_t>(i));
  }
}

const Endpoint& UdpRouter::endpoint(std::string_view name) const {
  for (const auto& e : endpoints_) {
    if (e.name() == name) {
      return e;
    }
  }
  throw RouterError("mavlink router: no endpoint named '" + std::string(name) + "'");
}

std::size_t UdpRouter::poll(std::chrono::milliseconds timeout) {
  const std::size_t ready = epoll_.wait(events_, timeout);
  const Clock::time_point now = Clock::now();
  std::size_t datagrams = 0;
  for (std::size_t k = 0; k < ready; ++k) {
    datagrams += drain(events_[k].data.u32, now);
  }
  return datagrams;
}

std::size_t UdpRouter::drain(std::size_t index, Clock::time_point now) {
  Endpoint& source = endpoints_[index];
  const auto forward = [&](const mavlink::Frame& frame) {
    EndpointMask to = router_.route(index, frame);
    while (to != 0) {
      const auto j = static_cast<std::size_t>(std::countr_zero(to));
      to &= to - 1;
      endpoints_[j].send(frame);
    }
  };
  std::size_t n = 0;
  for (; n < kBurst; ++n) {
    const RxOutcome r = source.receive(
        buffer_, now, [&] { router_.forget_endpoint(index); }, forward);
    if (!r.datagram) {
      break;
    }
  }
  return n;
}

}  // namespace vdt::mavlink_router
