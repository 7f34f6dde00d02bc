// The example site of config/dds/site.xml recreated on network namespaces: four hosts on one bridge, the
// installation (`cmake --install` of this build) in a directory of the test's own, each host's services run by
// vdt-launch from the installed launch files, and `vdt` run inside a host to act and observe as a user would.
// Everything it makes (namespaces, veths, bridge, rules, processes) goes when it goes, also when a test fails.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "vdt/faults/netns.hpp"
#include "vdt/faults/process.hpp"

namespace vdt::netns_test {

namespace fs = std::filesystem;

// Installs the build tree into `prefix` (once per test binary); throws with cmake's output on failure.
void install_to(const fs::path& prefix);

struct HostAddress {
  std::string name, address;
};
inline const std::vector<HostAddress> kSiteHosts{
    {"twin", "198.18.15.10"}, {"gateway", "198.18.15.20"}, {"operator", "198.18.15.30"}, {"observer", "198.18.15.40"}};

class Site {
 public:
  // mode: "lan", "ds" or "secure" (which launch files and which profiles; "secure" needs the PKI made by the
  // installed make-pki.sh in etc/vdt/pki).
  Site(const std::string& lab_prefix, fs::path work_dir, fs::path prefix, std::string mode);
  ~Site();

  faults::Lab& lab() { return lab_; }
  const fs::path& prefix() const { return prefix_; }
  const fs::path& work_dir() const { return work_; }
  std::string client_profile() const {
    return mode_ == "ds" ? "vdt.ds.client" : mode_ == "secure" ? "vdt.secure.vdt.operator" : "vdt.lan";
  }
  std::string observer_profile() const {
    return mode_ == "ds" ? "vdt.ds.observer" : mode_ == "secure" ? "vdt.secure.vdt.observer" : "vdt.lan";
  }
  fs::path profiles_file() const;

  // vdt-launch on the host's installed launch file (share/vdt/hosts/<mode>/<host>.yaml).
  faults::Process& launch(const std::string& host);
  // vdt-launch on another launch file (e.g. a copy of an installed one with changes).
  faults::Process& launch_file(const std::string& host, const fs::path& file);
  faults::Process* launcher(const std::string& host);
  // A program of the installation run in a host's namespace, in the background, output to work/<log>.log.
  faults::Process& start(const std::string& host, const std::string& log, const std::string& program,
                         std::vector<std::string> args, const std::string& profile,
                         std::vector<std::pair<std::string, std::string>> extra_env = {});
  // `vdt ARGS` in a host's namespace to completion: its exit code and output.
  std::pair<int, std::string> vdt(const std::string& host, const std::vector<std::string>& args,
                                  const std::string& profile = "");
  // The environment a program of the site needs (profiles file, profile, domain).
  std::vector<std::pair<std::string, std::string>> environment(const std::string& profile) const;
  // Stops every launcher (reverse order of start) and returns their exit codes.
  std::map<std::string, int> stop_launchers();
  // The tail of a log under the work directory (for failure messages).
  std::string log_tail(const fs::path& file, size_t bytes = 3000) const;
  std::string all_logs() const;

 private:
  fs::path work_, prefix_;
  std::string mode_;
  faults::Lab lab_;
  std::vector<std::pair<std::string, std::unique_ptr<faults::Process>>> launchers_;
  std::vector<std::unique_ptr<faults::Process>> others_;
};

// Every JSON line of a file (lines that do not parse are skipped: a line may be cut at a kill).
std::vector<nlohmann::json> read_json_lines(const fs::path& file);

}  // namespace vdt::netns_test
