// Packet counters of the network interfaces (/proc/net/dev), to see whether anything left loopback.
#pragma once

#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace vdt::interop {

struct InterfaceCounters {
  uint64_t rx_packets = 0;
  uint64_t tx_packets = 0;
};

// Interface name -> counters; empty if /proc/net/dev cannot be read.
inline std::map<std::string, InterfaceCounters> read_net_counters() {
  std::map<std::string, InterfaceCounters> result;
  std::ifstream in("/proc/net/dev");
  std::string line;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;  // the two header lines
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    std::istringstream fields(line.substr(colon + 1));
    uint64_t v[10] = {};
    for (auto& x : v) fields >> x;
    // rx: bytes packets errs drop fifo frame compressed multicast; tx: bytes packets ...
    result[name] = InterfaceCounters{v[1], v[9]};
  }
  return result;
}

}  // namespace vdt::interop
