// The vdt subcommands. Each registers itself on the root CLI and, when chosen, runs to completion or until
// Ctrl-C, leaving its exit code in Shared::exit_code.
#pragma once

#include <CLI/CLI.hpp>

#include "observer.hpp"
#include "vdt/app/stop_signal.hpp"

namespace vdt::cli {

inline constexpr int kExitTimeout = 3;  // the awaited samples did not come

struct Shared {
  BusOptions bus;
  app::StopSignal& stop;
  int exit_code = 0;
};

void register_list(CLI::App& root, Shared& shared);
void register_echo(CLI::App& root, Shared& shared);
void register_rate(CLI::App& root, Shared& shared);
void register_health(CLI::App& root, Shared& shared);
void register_pub(CLI::App& root, Shared& shared);
void register_recover(CLI::App& root, Shared& shared);
void register_replay(CLI::App& root, Shared& shared);
void register_export(CLI::App& root, Shared& shared);
void register_report(CLI::App& root, Shared& shared);
void register_fly(CLI::App& root, Shared& shared);
void register_fault(CLI::App& root, Shared& shared);
void register_aerodb(CLI::App& root, Shared& shared);
void register_signing(CLI::App& root, Shared& shared);

}  // namespace vdt::cli
