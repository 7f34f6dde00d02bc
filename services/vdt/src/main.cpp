// vdt: the command-line observer of the AAM-VDT bus, in the spirit of `ros2 topic`.
#include "commands.hpp"
#include "vdt/app/program.hpp"

int main(int argc, char** argv) {
  vdt::app::StopSignal stop;
  CLI::App cli{"vdt: observe and poke the AAM-VDT bus (topics, samples, rates, service health)", "vdt"};
  cli.set_version_flag("--version", std::string(vdt::app::version()));
  cli.require_subcommand(1);
  vdt::cli::Shared shared{{}, stop};
  cli.add_option("-d,--domain", shared.bus.domain, "DDS domain id (default: VDT_DOMAIN_ID, then 0)");
  cli.add_option("--profile", shared.bus.profile, "DDS participant profile (default: VDT_DDS_PROFILE, then vdt.localhost)");
  vdt::cli::register_list(cli, shared);
  vdt::cli::register_echo(cli, shared);
  vdt::cli::register_rate(cli, shared);
  vdt::cli::register_health(cli, shared);
  vdt::cli::register_pub(cli, shared);
  vdt::cli::register_recover(cli, shared);
  vdt::cli::register_replay(cli, shared);
  vdt::cli::register_export(cli, shared);
  vdt::cli::register_report(cli, shared);
  vdt::cli::register_fly(cli, shared);
  vdt::cli::register_fault(cli, shared);
  vdt::cli::register_aerodb(cli, shared);
  vdt::cli::register_signing(cli, shared);
  return vdt::app::run_guarded("vdt", [&]() -> int {
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return cli.exit(e) == 0 ? vdt::app::kExitOk : vdt::app::kExitUsage;
    }
    return shared.exit_code;
  });
}
