// vdt-scenario: the seed's pre-validation as one job (docs/SCENARIO.md). The runner starts every part of the
// tele-operation loop as its own process, flies the script (operator commands and injected faults) and writes
// the report; exit 1 if any part or any bound failed, 78 for a bad scenario file.
#include <ctime>
#include <filesystem>

#include "fleet_runner.hpp"
#include "runner.hpp"

namespace sc = vdt::scenario;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::optional<sc::ScenarioConfig> config;
  std::string output_dir;
  std::optional<int> fleet_count;
  vdt::runtime::ServiceDefinition service;
  service.name = "scenario";
  service.description = "vdt-scenario: runs the tele-operation scenario end to end and writes its report";
  service.add_options = [&](CLI::App& cli) {
    cli.add_option("--output-dir", output_dir, "run directory (default: runs/scenario-<date>-<time>)");
    cli.add_option("--fleet", fleet_count, "a fleet scenario: fly this many vehicles (overrides scenario.fleet.count)")
        ->check(CLI::Range(1, 100));
  };
  service.configure = [&](const vdt::config::Node& root) {
    config = sc::read_scenario(root);
    if (fleet_count && !config->fleet) root.child("scenario").fail("--fleet needs a fleet scenario (a fleet: section)");
    if (fleet_count) config->fleet->count = *fleet_count;
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    fs::path dir = output_dir;
    if (dir.empty()) {
      char stamp[32];
      const std::time_t now = std::time(nullptr);
      std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
      dir = fs::path("runs") / (std::string("scenario-") + stamp);
    }
    const fs::path bin = fs::canonical("/proc/self/exe").parent_path();
    if (config->fleet) {
      sc::FleetRunner fleet(ctx, *config, fs::absolute(dir), bin);
      try {
        return fleet.run();
      } catch (const std::exception& e) {
        fleet.say(std::string("FAILED: ") + e.what());
        fleet.stop_all();
        return 1;
      }
    }
    sc::Runner runner(ctx, *config, fs::absolute(dir), bin);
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
