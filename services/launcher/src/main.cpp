// vdt-launch FILE: runs one host's services from its launch file (deploy/hosts/*.yaml): in dependency order,
// each gated on its ServiceHealth, crashed ones restarted with backoff (and said on vdt/system/event), all
// stopped in reverse order on SIGINT/SIGTERM. The launcher is a service itself: it has health and events.
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>

#include "launch_file.hpp"
#include "supervisor.hpp"

int main(int argc, char** argv) {
  // `vdt-launch FILE` is `vdt-launch --config FILE`: the launch file is the launcher's configuration.
  std::vector<std::string> args(argv, argv + argc);
  const std::set<std::string> takes_value{"-c", "--config", "-d", "--domain", "--state-dir", "--log-level", "--log-format"};
  bool has_config = false;
  for (const auto& a : args) has_config = has_config || a == "-c" || a == "--config" || a.rfind("--config=", 0) == 0;
  for (size_t i = 1; !has_config && i < args.size(); ++i) {
    if (takes_value.count(args[i])) {
      ++i;
    } else if (args[i].rfind("-", 0) != 0) {
      args.insert(args.begin() + static_cast<std::ptrdiff_t>(i), "--config");
      break;
    }
  }
  std::vector<char*> new_argv;
  for (auto& a : args) new_argv.push_back(a.data());
  std::filesystem::path launch_file;
  for (size_t i = 1; i + 1 < args.size(); ++i)
    if (args[i] == "-c" || args[i] == "--config") launch_file = args[i + 1];

  const auto dirs = vdt::launcher::InstallDirs::of_this_program();
  std::optional<vdt::launcher::LaunchPlan> plan;
  std::string state_dir;
  vdt::runtime::ServiceDefinition service;
  service.name = "vdt-launch";
  service.description = "vdt-launch FILE: start this host's services (deploy/hosts/*.yaml), keep them up, stop them";
  service.add_options = [&](CLI::App& app) {
    app.add_option("--state-dir", state_dir, "logs and working directories (overrides launch.state_dir)");
  };
  service.configure = [&](const vdt::config::Node& root) {
    if (launch_file.empty()) root.fail("give the host's launch file: vdt-launch FILE");
    plan = vdt::launcher::read_launch_plan(root, dirs, std::filesystem::absolute(launch_file).parent_path(),
                                           state_dir.empty() ? std::nullopt : std::optional(std::filesystem::absolute(state_dir)));
    // The host's DDS profile is the launcher's own and its children's (they inherit the environment). This
    // runs before the bus participant exists, while the process has one thread. A domain given in the
    // environment (tests, a shell) wins over the file, as everywhere else.
    if (plan->dds_profiles) setenv("VDT_DDS_PROFILES", plan->dds_profiles->c_str(), 1);
    if (plan->dds_profile) setenv("VDT_DDS_PROFILE", plan->dds_profile->c_str(), 1);
    if (plan->domain_id && !std::getenv("VDT_DOMAIN_ID"))
      setenv("VDT_DOMAIN_ID", std::to_string(*plan->domain_id).c_str(), 1);
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::launcher::Supervisor supervisor(ctx, *plan, dirs);
    return supervisor.run();
  };
  return vdt::runtime::run_service(static_cast<int>(new_argv.size()), new_argv.data(), service);
}
