// What every AAM-VDT program shares at its edge: --help and --version, --config FILE, --log-level,
// --log-format; loading and validating the config file (unknown keys are errors); exit codes.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "vdt/app/logger.hpp"
#include "vdt/config/config.hpp"

namespace vdt::app {

std::string_view version();  // the project version, e.g. 0.1.0

// Exit codes, as sysexits(3) where one fits.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 64;
inline constexpr int kExitConfig = 78;

struct CommonOptions {
  std::optional<std::filesystem::path> config_file;
  std::string log_level = "info";
  std::string log_format = "text";
};

// Adds the common options and --version to a CLI11 app.
void add_common_options(CLI::App& cli, CommonOptions& options);

// The program's configuration: the file given with --config, or an empty document named "<defaults>".
config::Document load_config(const CommonOptions& options);

// Runs body, turning the errors every program can meet into a message and an exit code: a bad config file
// (file, key, reason) gives kExitConfig, any other exception kExitFailure.
int run_guarded(const std::string& program, const std::function<int()>& body);

}  // namespace vdt::app
