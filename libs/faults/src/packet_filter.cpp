#include "vdt/faults/packet_filter.hpp"

#include <unistd.h>

#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <sstream>

#include "vdt/faults/command.hpp"

namespace vdt::faults {

namespace {
// Unique among the live rules of this process: the object's address; with the pid, among every process.
std::string tag_for(const void* rule) {
  char tag[64];
  std::snprintf(tag, sizeof tag, "vdt:%d:%p", static_cast<int>(::getpid()), rule);
  return tag;
}
}  // namespace

IptablesRule::IptablesRule(std::string netns, std::string chain, std::vector<std::string> match)
    : netns_(std::move(netns)), chain_(std::move(chain)), match_(std::move(match)), tag_(tag_for(this)) {
  must_run(command("-A"));
  description_ = command_line(command("-A"));
}

std::optional<std::uint64_t> IptablesRule::packets() const {
  std::vector<std::string> c;
  if (!netns_.empty()) c = {"ip", "netns", "exec", netns_};
  c.insert(c.end(), {"iptables-save", "-c", "-t", "filter"});
  const CommandResult r = run_command(c);
  if (r.exit_code != 0) return std::nullopt;
  // "[packets:bytes] -A INPUT ... --comment vdt:..."
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(tag_) == std::string::npos || line.empty() || line[0] != '[') continue;
    try {
      return std::stoull(line.substr(1, line.find(':') - 1));
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return std::nullopt;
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
  c.insert(c.end(), {"-m", "comment", "--comment", tag_, "-j", "DROP"});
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

std::pair<int, int> DomainLoss::rtps_ports(int domain) {
  const int base = 7400 + 250 * domain;
  return {base, base + 249};
}

namespace {
std::vector<std::string> domain_match(int domain, double p, const std::string& interface) {
  if (domain < 0 || DomainLoss::rtps_ports(domain).second > 65535)
    throw FaultError("domain " + std::to_string(domain) + " has no RTPS ports below 65536");
  auto random = random_match("-i", interface, p);  // -i IF -m statistic ...
  const auto [first, last] = DomainLoss::rtps_ports(domain);
  std::vector<std::string> m{random[0], random[1], "-p", "udp", "--dport", std::to_string(first) + ":" + std::to_string(last),
                             // The IP header's length from its first byte, then the 8-byte UDP header: the payload.
                             "-m", "u32", "--u32", "0>>22&0x3C@8=0x52545053"};
  m.insert(m.end(), random.begin() + 2, random.end());
  return m;
}
}  // namespace

DomainLoss::DomainLoss(const std::string& netns, int domain, double probability, const std::string& interface)
    : rule_(netns, "INPUT", domain_match(domain, probability, interface)) {}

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
