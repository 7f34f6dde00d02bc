#include "vdt/faults/netns.hpp"

#include <signal.h>

#include <sstream>

#include "vdt/faults/command.hpp"

namespace vdt::faults {

std::vector<std::string> namespaces_with_prefix(const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream list(run_command({"ip", "netns", "list"}).output);
  std::string line;
  while (std::getline(list, line)) {
    // "name" or "name (id: 3)"
    const std::string name = line.substr(0, line.find(' '));
    if (!name.empty() && name.rfind(prefix, 0) == 0) out.push_back(name);
  }
  return out;
}

void remove_namespace(const std::string& name) {
  std::istringstream pids(run_command({"ip", "netns", "pids", name}).output);
  for (std::string pid; pids >> pid;) {
    try {
      ::kill(std::stoi(pid), SIGKILL);
    } catch (const std::exception&) {
    }
  }
  run_command({"ip", "netns", "del", name});
}

Namespace::Namespace(std::string name) : name_(std::move(name)) {
  must_run({"ip", "netns", "add", name_});
  try {
    must_run({"ip", "-n", name_, "link", "set", "lo", "up"});
  } catch (...) {
    remove_namespace(name_);
    throw;
  }
}

Namespace::~Namespace() { remove_namespace(name_); }

std::string Namespace::run(const std::vector<std::string>& argv) const {
  std::vector<std::string> full{"ip", "netns", "exec", name_};
  full.insert(full.end(), argv.begin(), argv.end());
  return must_run(full);
}

Lab::Lab(std::string prefix) : prefix_(std::move(prefix)) {
  if (prefix_.empty() || prefix_.size() > 8 || prefix_.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") != std::string::npos)
    throw FaultError("lab prefix '" + prefix_ + "' must be 1..8 characters of [a-z0-9-]");
  for (const auto& leftover : namespaces_with_prefix(prefix_)) remove_namespace(leftover);
  switch_ = std::make_unique<Namespace>(prefix_ + "sw");
  must_run({"ip", "-n", switch_->name(), "link", "add", "br0", "type", "bridge"});
  must_run({"ip", "-n", switch_->name(), "link", "set", "br0", "up"});
}

Lab::~Lab() {
  hosts_.clear();  // each deletes its namespace, and with it its veth (the peer in the switch goes too)
  switch_.reset();
}

std::string Lab::bridge_port(const std::string& name) const { return "port" + std::to_string(port_index_.at(name)); }

Namespace& Lab::add_host(const std::string& name, const std::string& cidr_address) {
  if (hosts_.count(name)) throw FaultError("lab " + prefix_ + ": host " + name + " exists already");
  auto ns = std::make_unique<Namespace>(prefix_ + name);
  port_index_[name] = static_cast<int>(port_index_.size());
  const std::string port = bridge_port(name);
  // Both ends are created directly in their namespaces: nothing ever appears in the machine's own.
  must_run({"ip", "link", "add", "eth0", "netns", ns->name(), "type", "veth", "peer", "name", port, "netns",
            switch_->name()});
  must_run({"ip", "-n", switch_->name(), "link", "set", port, "master", "br0"});
  must_run({"ip", "-n", switch_->name(), "link", "set", port, "up"});
  must_run({"ip", "-n", ns->name(), "addr", "add", cidr_address, "dev", "eth0"});
  must_run({"ip", "-n", ns->name(), "link", "set", "eth0", "up"});
  auto& ref = *ns;
  hosts_.emplace(name, std::move(ns));
  return ref;
}

Namespace& Lab::host(const std::string& name) {
  auto it = hosts_.find(name);
  if (it == hosts_.end()) throw FaultError("lab " + prefix_ + " has no host " + name);
  return *it->second;
}

void Lab::link_down(const std::string& name) {
  host(name);
  must_run({"ip", "-n", switch_->name(), "link", "set", bridge_port(name), "down"});
}

void Lab::link_up(const std::string& name) {
  host(name);
  must_run({"ip", "-n", switch_->name(), "link", "set", bridge_port(name), "up"});
}

std::vector<std::string> Lab::namespace_names() const {
  std::vector<std::string> out{switch_->name()};
  for (const auto& [n, ns] : hosts_) out.push_back(ns->name());
  return out;
}

}  // namespace vdt::faults
