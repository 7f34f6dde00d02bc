// vdt-scenario: the seed's pre-validation as one job (docs/SCENARIO.md). The runner starts every part of the
// tele-operation loop as its own process, flies the script (operator commands and injected faults) and writes
// the report; exit 1 if any part or any bound failed, 78 for a bad scenario file.
#include <ctime>
#include <filesystem>

#include "runner.hpp"

namespace sc = vdt::scenario;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::optional<sc::ScenarioConfig> config;
  std::string output_dir;
  vdt::runtime::ServiceDefinition service;
  service.name = "scenario";
  service.description = "vdt-scenario: runs the tele-operation scenario end to end and writes its report";
  service.add_options = [&](CLI::App& cli) {
    cli.add_option("--output-dir", output_dir, "run directory (default: runs/scenario-<date>-<time>)");
  };
  service.configure = [&](const vdt::config::Node& root) { config = sc::read_scenario(root); };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    fs::path dir = output_dir;
    if (dir.empty()) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
      dir = fs::path("runs") / (std::string("scenario-") + stamp);
    }
    sc::Runner runner(ctx, *config, fs::absolute(dir), fs::canonical("/proc/self/exe").parent_path());
    try {
      return runner.run();
    } catch (const std::exception& e) {
      runner.say(std::string("FAILED: ") + e.what());
      runner.stop_all();
      return 1;
    }
  };
  return vdt::runtime::run_service(argc, argv, service);
}
