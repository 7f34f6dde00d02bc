#pragma once

// An IPv4 address and port. Kept in host byte order so that comparisons and the loopback test read plainly;
// conversion to sockaddr_in happens only inside the socket code.

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace vdt::mavlink_router {

struct Ipv4Address {
  std::uint32_t ip = 0;  // host byte order: 127.0.0.1 is 0x7F000001
  std::uint16_t port = 0;

  [[nodiscard]] bool is_loopback() const noexcept { return (ip >> 24U) == 127U; }
  auto operator<=>(const Ipv4Address&) const = default;
};

constexpr Ipv4Address loopback(std::uint16_t port) noexcept {
  return {0x7F000001U, port};
}

// Dotted quad ("127.0.0.1") into an address with the given port; nullopt when the text is not exactly four
// decimal numbers 0..255 (no host names: a router must not depend on a resolver).
std::optional<Ipv4Address> parse_ipv4(std::string_view text, std::uint16_t port = 0);

// "127.0.0.1" and "127.0.0.1:14550".
std::string ip_to_string(std::uint32_t ip);
std::string to_string(const Ipv4Address& address);

}  // namespace vdt::mavlink_router
