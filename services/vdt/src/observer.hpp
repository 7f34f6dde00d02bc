// What the vdt subcommands share: joining the bus as a quiet observer, finding a catalog topic by name, and
// printing lines from several DDS threads without interleaving them.
#pragma once

#include <iostream>
#include <mutex>
#include <optional>
#include <string>

#include "vdt/app/stop_signal.hpp"
#include "vdt/bus/participant.hpp"
#include "vdt/bus/topics.hpp"

namespace vdt::cli {

struct BusOptions {
  std::optional<int> domain;
  std::string profile;
};

// An observer participant: it creates only the readers a subcommand asks for and never writes unless asked (pub).
bus::Participant join_bus(const BusOptions& options, const std::string& what,
                          eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);

// Calls f(topic) with the catalog topic of that name; throws std::invalid_argument listing the known names.
template <class F>
void with_topic(const std::string& name, F&& f) {
  bool found = false;
  std::string known;
  bus::for_each_topic([&](const auto& topic) {
    known += "\n  " + std::string(topic.name);
    if (topic.name == name) {
      found = true;
      f(topic);
    }
  });
  if (!found) throw std::invalid_argument("unknown topic '" + name + "'; the catalog has:" + known);
}

class LinePrinter {
 public:
  void print(const std::string& line) {
    std::lock_guard lock(mutex_);
    std::cout << line << '\n' << std::flush;
  }

 private:
  std::mutex mutex_;
};

int64_t now_ns();

}  // namespace vdt::cli
