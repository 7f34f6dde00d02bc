#include "vdt/faults/packet_filter.hpp"

#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>

#include "vdt/faults/command.hpp"

namespace vdt::faults {

IptablesRule::IptablesRule(std::string netns, std::string chain, std::vector<std::string> match)
    : netns_(std::move(netns)), chain_(std::move(chain)), match_(std::move(match)) {
  must_run(command("-A"));
  description_ = command_line(command("-A"));
}

IptablesRule::~IptablesRule() {
  // Deleted by its full specification, so that other rules (another fault, another test) stay.
  run_command(command("-D"));
}

std::vector<std::string> IptablesRule::command(const std::string& action) const {
  std::vector<std::string> c;
  if (!netns_.empty()) c = {"ip", "netns", "exec", netns_};
  c.insert(c.end(), {"iptables", "-w", "5", action, chain_});
  c.insert(c.end(), match_.begin(), match_.end());
  c.insert(c.end(), {"-j", "DROP"});
  return c;
}

Partition::Partition(const std::string& netns, const std::string& interface)
    : in_(netns, "INPUT", {"-i", interface}), out_(netns, "OUTPUT", {"-o", interface}) {}

namespace {
std::vector<std::string> random_match(const std::string& dir, const std::string& interface, double p) {
  if (!(p > 0.0 && p <= 1.0)) throw FaultError("loss probability " + std::to_string(p) + " is outside (0, 1]");
  char prob[32];
  std::snprintf(prob, sizeof prob, "%.4f", p);
  return {dir, interface, "-m", "statistic", "--mode", "random", "--probability", prob};
}
}  // namespace

RandomLoss::RandomLoss(const std::string& netns, double probability, const std::string& interface)
    : in_(netns, "INPUT", random_match("-i", interface, probability)),
      out_(netns, "OUTPUT", random_match("-o", interface, probability)) {}

BurstLoss::BurstLoss(std::string netns, std::chrono::milliseconds burst, std::chrono::milliseconds period,
                     std::string interface) {
  if (burst <= std::chrono::milliseconds(0) || period <= burst)
    throw FaultError("a burst must be positive and shorter than its period");
  { Partition probe(netns, interface); }  // fails here, in the caller's thread, if iptables cannot run
  thread_ = std::jthread([=](std::stop_token stop) {
    std::mutex m;
    std::condition_variable_any cv;
    std::unique_lock lock(m);
    while (!stop.stop_requested()) {
      try {
        Partition on(netns, interface);
        cv.wait_for(lock, stop, burst, [] { return false; });
      } catch (const FaultError& e) {
        std::fprintf(stderr, "burst loss in %s: %s\n", netns.c_str(), e.what());
      }
      cv.wait_for(lock, stop, period - burst, [] { return false; });
    }
  });
}

BurstLoss::~BurstLoss() {
  thread_.request_stop();
  thread_.join();
}

}  // namespace vdt::faults
