// Packet faults inside one network namespace with iptables (this kernel has no netem and no tc classifiers):
// a partition (every packet on the host's site interface dropped), random loss (statistic module) and bursts
// (the partition switched on and off on a schedule). Each rule is deleted when its object goes, so a failing
// test heals the network it broke.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace vdt::faults {

// One iptables rule, appended to `chain` (INPUT or OUTPUT) of the filter table in `netns` ("" = this
// namespace, for use inside a host by hand). It carries a comment of its own (vdt:<pid>:<n>), so that its
// counters can be read back and it is deleted exactly, whatever other rules share the chain.
class IptablesRule {
 public:
  IptablesRule(std::string netns, std::string chain, std::vector<std::string> match);
  ~IptablesRule();
  IptablesRule(const IptablesRule&) = delete;
  IptablesRule& operator=(const IptablesRule&) = delete;
  const std::string& description() const { return description_; }
  // The packets it has dropped so far (iptables-save -c), or nothing if the counters cannot be read.
  std::optional<std::uint64_t> packets() const;

 private:
  std::vector<std::string> command(const std::string& action) const;
  std::string netns_, chain_;
  std::vector<std::string> match_;
  std::string tag_;
  std::string description_;
};

// Drops every packet in and out of `interface` (the site link; loopback keeps working, as does a host's
// MAVLink to its aircraft).
class Partition {
 public:
  Partition(const std::string& netns, const std::string& interface = "eth0");

 private:
  IptablesRule in_, out_;
};

// Drops each packet in and out of `interface` with probability p, independently.
class RandomLoss {
 public:
  RandomLoss(const std::string& netns, double probability, const std::string& interface = "eth0");

 private:
  IptablesRule in_, out_;
};

// Drops each arriving RTPS packet of one DDS domain with probability p: matched on the domain's 250 ports (7400 +
// 250 * domain) and on the "RTPS" magic at the start of the UDP payload, so nothing else sent to those ports
// (a MAVLink datagram on an ephemeral port in the range) and no other domain is touched. On `interface`'s INPUT
// ("lo": the services of one host talking to each other) in `netns`.
class DomainLoss {
 public:
  DomainLoss(const std::string& netns, int domain, double probability, const std::string& interface = "lo");
  const std::string& description() const { return rule_.description(); }
  std::optional<std::uint64_t> packets() const { return rule_.packets(); }
  static std::pair<int, int> rtps_ports(int domain);  // first, last

 private:
  IptablesRule rule_;
};

// Drops everything for `burst` once every `period` (the first burst starts at once).
class BurstLoss {
 public:
  BurstLoss(std::string netns, std::chrono::milliseconds burst, std::chrono::milliseconds period,
            std::string interface = "eth0");
  ~BurstLoss();

 private:
  std::jthread thread_;
};

}  // namespace vdt::faults
