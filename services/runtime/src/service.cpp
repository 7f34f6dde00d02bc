#include "vdt/runtime/service.hpp"

#include <iostream>

#include "vdt/app/program.hpp"
#include "vdt/runtime/health.hpp"
#include "vdt/runtime/systemd_notify.hpp"

namespace vdt::runtime {

ServiceContext::ServiceContext(const app::Logger& log, app::StopSignal& stop, bus::Participant& bus,
                               HealthPublisher& health, EventPublisher& events)
    : log_(log), stop_(stop), bus_(bus), health_(health), events_(events) {}

void ServiceContext::set_health(msg::ServiceState state, const std::string& detail) { health_.set(state, detail); }

void ServiceContext::event(msg::Severity severity, const std::string& code, const std::string& text,
                           const std::string& vehicle_id, uint32_t related_sequence) {
  events_.publish(severity, code, text, vehicle_id, related_sequence);
}

int run_service(int argc, char** argv, const ServiceDefinition& service) {
  // Before any thread exists, so that every thread inherits the blocked signals.
  app::StopSignal stop;
  CLI::App cli{service.description, service.name};
  app::CommonOptions common;
  app::add_common_options(cli, common);
  std::optional<int> domain;
  bool check_config = false;
  cli.add_option("-d,--domain", domain, "DDS domain id (default: VDT_DOMAIN_ID, then config dds.domain_id, then 0)");
  cli.add_flag("--check-config", check_config, "validate the configuration and exit");
  service.add_options(cli);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? app::kExitOk : app::kExitUsage;
  }

  return app::run_guarded(service.name, [&]() -> int {
    auto config = app::load_config(common);
    auto root = config.root();
    std::optional<int> config_domain;
    std::optional<std::string> config_profile;
    if (auto dds = root.find("dds")) {
      if (auto d = dds->find("domain_id")) config_domain = d->as<int>();
      if (auto p = dds->find("profile")) config_profile = p->as<std::string>();
    }
    service.configure(root);
    config.reject_unknown_keys();
    const int domain_id = bus::resolve_domain_id(domain, config_domain);
    const std::string profile = bus::resolve_profile(config_profile);
    if (check_config) {
      std::cout << config.source() << ": configuration is valid\n";
      return app::kExitOk;
    }

    app::Logger log(service.name, app::parse_log_level(common.log_level), app::parse_log_format(common.log_format));
    bus::ParticipantOptions options;
    options.name = service.name;
    options.domain_id = domain_id;
    options.profile = profile;
    bus::Participant participant(options);
    HealthPublisher health(participant, service.name);
    EventPublisher events(participant, service.name);
    log.info("service.start", {{"instance", health.instance_id()},
                               {"domain", domain_id},
                               {"profile", profile},
                               {"config", config.source()},
                               {"version", std::string(app::version())}});
    ServiceContext ctx(log, stop, participant, health, events);
    health.set(msg::SERVICE_STATE_RUNNING, "");
    systemd_notify("READY=1");  // Type=notify units count as started from here
    const int rc = service.run(ctx);
    systemd_notify("STOPPING=1");
    log.info("service.stop", {{"exit_code", rc}, {"signal", stop.signal_number()}});
    return rc;
  });
}

}  // namespace vdt::runtime
