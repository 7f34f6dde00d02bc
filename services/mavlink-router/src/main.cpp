// mavlink-router: forwards MAVLink between UDP endpoints - the vehicle (or PX4 SITL), the offboard bridge and
// QGroundControl - learning which system lives behind which endpoint and sending targeted frames only there
// (docs/MAVLINK_ROUTER.md). It has no DDS: options, config, logging and shutdown come from libs/app.
#include <chrono>
#include <iostream>

#include "stats_log.hpp"
#include "vdt/app/logger.hpp"
#include "vdt/app/program.hpp"
#include "vdt/app/stop_signal.hpp"
#include "vdt/mavlink_router/config.hpp"
#include "vdt/mavlink_router/udp_router.hpp"

namespace {
// How long one wait may last: bounds the reaction to SIGTERM and the jitter of the stats period.
constexpr std::chrono::milliseconds kPollTimeout{100};
}  // namespace

int main(int argc, char** argv) {
  // Before any other thread, so that every thread inherits the blocked signals.
  vdt::app::StopSignal stop;
  const std::string name = "mavlink-router";
  CLI::App cli{
      "mavlink-router: routes MAVLink 2 between UDP endpoints (server: lock onto the first sender; "
      "client: send to a fixed address)",
      name};
  vdt::app::CommonOptions common;
  vdt::app::add_common_options(cli, common);
  bool check_config = false;
  cli.add_flag("--check-config", check_config, "validate the configuration and exit");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? vdt::app::kExitOk : vdt::app::kExitUsage;
  }

  return vdt::app::run_guarded(name, [&]() -> int {
    auto doc = vdt::app::load_config(common);
    const auto config = vdt::mavlink_router::read_router_config(doc.root());
    doc.reject_unknown_keys();
    if (check_config) {
      std::cout << doc.source() << ": configuration is valid\n";
      return vdt::app::kExitOk;
    }
    vdt::app::Logger log(name, vdt::app::parse_log_level(common.log_level),
                         vdt::app::parse_log_format(common.log_format));
    vdt::mavlink_router::UdpRouter router(config);
    vdt::mavlink_router_service::log_endpoints_opened(log, router);
    log.info("router.ready", {{"endpoints", router.endpoint_count()},
                              {"config", doc.source()},
                              {"version", std::string(vdt::app::version())}});
    log.flush();

    using Clock = std::chrono::steady_clock;
    auto next_stats = Clock::now() + config.stats_period;
    while (!stop.stop_requested()) {
      router.poll(kPollTimeout);
      if (config.stats_period.count() > 0 && Clock::now() >= next_stats) {
        vdt::mavlink_router_service::log_stats(log, router, false);
        log.flush();
        next_stats = Clock::now() + config.stats_period;
      }
    }
    vdt::mavlink_router_service::log_stats(log, router, true);
    log.info("router.stop", {{"signal", stop.signal_number()}});
    return vdt::app::kExitOk;
  });
}
