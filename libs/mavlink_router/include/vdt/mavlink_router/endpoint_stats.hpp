#pragma once

// Counters of one endpoint. Frames in, bytes in and parse errors by kind are the endpoint's ParserStats;
// these are the datagram and send side.

#include <cstdint>
#include <string>

namespace vdt::mavlink_router {

struct EndpointStats {
  std::uint64_t rx_datagrams = 0;  // accepted datagrams (fed to the parser)
  std::uint64_t rx_bytes = 0;
  std::uint64_t rx_foreign = 0;  // datagrams from an address that is not the endpoint's peer: dropped
  std::uint64_t rx_errors = 0;   // failed receive calls, including datagrams larger than 64 KiB
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_bytes = 0;
  std::uint64_t drop_filtered = 0;     // refused by the endpoint's msg id filter
  std::uint64_t drop_no_peer = 0;      // server endpoint that has not heard from anyone yet
  std::uint64_t drop_would_block = 0;  // socket send buffer full
  std::uint64_t tx_errors = 0;         // other send failures (e.g. network unreachable)
  std::uint64_t peer_locks = 0;        // server: first lock plus re-locks after a timeout

  [[nodiscard]] std::uint64_t drops() const noexcept {
    return drop_filtered + drop_no_peer + drop_would_block + tx_errors;
  }
};

// "rx_datagrams=3 rx_bytes=120 ..." for logs and test diagnostics.
std::string to_string(const EndpointStats& stats);

}  // namespace vdt::mavlink_router
