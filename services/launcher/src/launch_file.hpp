// A host's launch file (deploy/hosts/*.yaml): which services run on this machine, in which order, with which
// DDS profile, and how they are restarted. See docs/DEPLOYMENT.md for the format.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vdt/config/config.hpp"

namespace vdt::launcher {

enum class Readiness {
  Health,   // ready once its ServiceHealth (same pid) says RUNNING: every AAM-VDT service
  Started,  // ready once it has run for ready_delay_s (a program that publishes no health, e.g. the DS)
};

struct ServiceSpec {
  std::string name;
  std::filesystem::path program;  // a bare name is looked up beside vdt-launch, then on PATH
  std::vector<std::string> args;
  std::vector<std::string> after;  // names that must be ready first
  std::map<std::string, std::string> environment;
  std::filesystem::path working_dir;  // "" = the state directory
  Readiness ready = Readiness::Health;
  double ready_timeout_s = 60;
  double ready_delay_s = 1;
  int stop_signal = 15;  // SIGTERM; the 2.9.1 discovery server needs SIGINT
  double stop_timeout_s = 10;
  bool restart = true;
};

struct RestartPolicy {
  double initial_backoff_s = 1;
  double max_backoff_s = 30;
  int max_restarts = 10;     // in a row without a stable run; then the launcher gives up on that service
  double stable_after_s = 60;  // a run this long resets the backoff
};

struct LaunchPlan {
  std::string host;
  std::filesystem::path state_dir;  // logs and working directories
  std::optional<std::filesystem::path> dds_profiles;
  std::optional<std::string> dds_profile;
  std::optional<int> domain_id;
  RestartPolicy restart;
  std::vector<ServiceSpec> services;  // in start order (dependencies first)
};

// Where the installation is: {prefix}, {bin}, {etc}, {share} in the launch file, from this program's path.
struct InstallDirs {
  std::filesystem::path prefix, bin, etc, share;
  static InstallDirs of_this_program();
};

// Reads launch.* from the document; {prefix} {bin} {etc} {share} {state} {host} are replaced in every string,
// relative paths are taken relative to launch_dir (the launch file's directory). Orders the services by `after` (an unknown name or a
// cycle is an error naming the key).
LaunchPlan read_launch_plan(const config::Node& root, const InstallDirs& dirs,
                            const std::filesystem::path& launch_dir,
                            std::optional<std::filesystem::path> state_dir_override = std::nullopt);

int signal_number(const config::Node& node);

}  // namespace vdt::launcher
