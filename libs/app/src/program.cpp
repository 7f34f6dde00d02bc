#include "vdt/app/program.hpp"

#include <iostream>

#include "vdt/app/version.hpp"

namespace vdt::app {

std::string_view version() { return kVersion; }

void add_common_options(CLI::App& cli, CommonOptions& options) {
  cli.set_version_flag("--version", std::string(kVersion));
  cli.add_option("-c,--config", options.config_file, "YAML configuration file")->check(CLI::ExistingFile);
  cli.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  cli.add_option("--log-format", options.log_format, "text or json")->capture_default_str();
}

config::Document load_config(const CommonOptions& options) {
  if (options.config_file) return config::Document::load_file(*options.config_file);
  return config::Document::parse("", "<defaults>");
}

int run_guarded(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::cerr << program << ": configuration error: " << e.what() << '\n';
    return kExitConfig;
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << '\n';
    return kExitFailure;
  }
}

}  // namespace vdt::app
