// Hosts on one Ethernet segment inside network namespaces that this process creates and removes: the bus can
// be split, starved and healed like a real LAN without touching the machine's own network. The bridge lives in
// a namespace of its own too, so the machine's namespace never gets an interface or an address.
//
// Every name starts with the lab's prefix; a lab first removes leftovers of its prefix (a run that was killed
// before its destructors ran), and its destructor removes everything it made, processes in it included.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace vdt::faults {

// A network namespace of our own (ip netns add), loopback up; deleted with everything left running in it.
class Namespace {
 public:
  explicit Namespace(std::string name);
  ~Namespace();
  Namespace(const Namespace&) = delete;
  Namespace& operator=(const Namespace&) = delete;

  const std::string& name() const { return name_; }
  // Runs a command inside the namespace (ip netns exec) and returns its output; throws on failure.
  std::string run(const std::vector<std::string>& argv) const;

 private:
  std::string name_;
};

// Kills what runs in namespace `name` (SIGKILL) and deletes it; nothing if it does not exist.
void remove_namespace(const std::string& name);
// Every namespace whose name starts with `prefix`.
std::vector<std::string> namespaces_with_prefix(const std::string& prefix);

class Lab {
 public:
  // prefix: at most 8 characters ([a-z0-9-]); leftovers of that prefix are removed first.
  explicit Lab(std::string prefix);
  ~Lab();
  Lab(const Lab&) = delete;
  Lab& operator=(const Lab&) = delete;

  // A host: namespace <prefix><name> with interface eth0 at `address` (e.g. "198.18.15.10/24") on the bridge.
  Namespace& add_host(const std::string& name, const std::string& cidr_address);
  Namespace& host(const std::string& name);
  const std::string& prefix() const { return prefix_; }
  // The host's cable pulled out / put back (its end of the veth in the bridge goes down / up).
  void link_down(const std::string& name);
  void link_up(const std::string& name);
  // Names of the namespaces this lab made (for leak checks).
  std::vector<std::string> namespace_names() const;

 private:
  std::string bridge_port(const std::string& name) const;
  std::string prefix_;
  std::unique_ptr<Namespace> switch_;  // holds the bridge
  std::map<std::string, std::unique_ptr<Namespace>> hosts_;
  std::map<std::string, int> port_index_;
};

}  // namespace vdt::faults
