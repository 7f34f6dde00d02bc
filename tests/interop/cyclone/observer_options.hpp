// Command line of cyclone_observer: which topic of which domain, with which QoS, to observe or publish on.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vdt::cyclone {

struct ObserverOptions {
  int domain = 0;                            // --domain, else VDT_DOMAIN_ID, else 0
  std::string topic;                         // --topic (required), e.g. vdt/twin/vehicle_state
  std::string type;                          // --type (required), e.g. VehicleState or vdt::msg::VehicleState
  bool transient_local = false;              // --durability volatile|transient_local
  int32_t depth = 1;                         // --depth: KEEP_LAST depth
  uint32_t count = 1;                        // --count: samples to take before exiting; 0 = until the timeout.
                                             // With --publish: copies to write, 100 ms apart
  std::chrono::milliseconds timeout{30000};  // --timeout seconds
  std::optional<std::string> publish;        // --publish JSON: write this one sample instead of observing
  bool wait_signal = false;                  // --wait-signal: after matching, write only once SIGUSR1 arrives
};

// Parses argv (without the program name); throws ObserverError naming the bad option and value.
ObserverOptions parse_options(const std::vector<std::string>& args);

std::string usage();

}  // namespace vdt::cyclone
