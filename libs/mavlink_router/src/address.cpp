#include "vdt/mavlink_router/address.hpp"

#include <charconv>

namespace vdt::mavlink_router {

std::optional<Ipv4Address> parse_ipv4(std::string_view text, std::uint16_t port) {
  std::uint32_t ip = 0;
  const char* p = text.data();
  const char* const end = text.data() + text.size();
  for (int part = 0; part < 4; ++part) {
    if (part > 0) {
      if (p == end || *p != '.') {
        return std::nullopt;
      }
      ++p;
    }
    // Leading zeros are refused: inet_aton would read "010" as octal, a silent surprise in a config file.
    if (p == end || *p < '0' || *p > '9' || (*p == '0' && p + 1 != end && p[1] >= '0' && p[1] <= '9')) {
      return std::nullopt;
    }
    unsigned value = 0;
    const auto [next, ec] = std::from_chars(p, end, value);
    if (ec != std::errc{} || value > 255U || next - p > 3) {
      return std::nullopt;
    }
    ip = (ip << 8U) | value;
    p = next;
  }
  if (p != end) {
    return std::nullopt;
  }
  return Ipv4Address{ip, port};
}

std::string ip_to_string(std::uint32_t ip) {
  return std::to_string((ip >> 24U) & 0xFFU) + "." + std::to_string((ip >> 16U) & 0xFFU) + "." +
         std::to_string((ip >> 8U) & 0xFFU) + "." + std::to_string(ip & 0xFFU);
}

std::string to_string(const Ipv4Address& address) {
  return ip_to_string(address.ip) + ":" + std::to_string(address.port);
}

}  // namespace vdt::mavlink_router
