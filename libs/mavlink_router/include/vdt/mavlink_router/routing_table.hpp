#pragma once

// Which endpoints each (sysid, compid) has been heard on. Dense tables (256 systems, 65536 components) of
// endpoint bit masks, allocated once: learning and lookup on the hot path are an index and an OR.

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vdt::mavlink_router {

using EndpointMask = std::uint64_t;
inline constexpr std::size_t kMaxEndpoints = 64;

[[nodiscard]] constexpr EndpointMask endpoint_bit(std::size_t index) noexcept {
  return EndpointMask{1} << index;
}

class RoutingTable {
 public:
  RoutingTable() : components_(256U * 256U, 0) {}

  void learn(std::uint8_t sysid, std::uint8_t compid, std::size_t endpoint) noexcept {
    EndpointMask& c = components_[key(sysid, compid)];
    if (c == 0) {
      ++known_components_;
    }
    c |= endpoint_bit(endpoint);
    systems_[sysid] |= endpoint_bit(endpoint);
  }

  [[nodiscard]] EndpointMask system(std::uint8_t sysid) const noexcept { return systems_[sysid]; }
  [[nodiscard]] EndpointMask component(std::uint8_t sysid, std::uint8_t compid) const noexcept {
    return components_[key(sysid, compid)];
  }
  [[nodiscard]] std::size_t known_components() const noexcept { return known_components_; }

  // Drops everything learned on one endpoint (its peer changed: the systems behind the old one are gone).
  void forget_endpoint(std::size_t endpoint) noexcept {
    const EndpointMask keep = ~endpoint_bit(endpoint);
    known_components_ = 0;
    for (EndpointMask& c : components_) {
      c &= keep;
      known_components_ += c != 0 ? 1U : 0U;
    }
    for (EndpointMask& s : systems_) {
      s &= keep;
    }
  }

 private:
  static std::size_t key(std::uint8_t sysid, std::uint8_t compid) noexcept {
    return (std::size_t{sysid} << 8U) | compid;
  }

  std::vector<EndpointMask> components_;
  std::array<EndpointMask, 256> systems_{};
  std::size_t known_components_ = 0;
};

}  // namespace vdt::mavlink_router
