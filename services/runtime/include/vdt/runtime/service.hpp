// The runtime every AAM-VDT service runs in: the command line (--help, --version, --config, --domain,
// --check-config, log options), a validated config file, one participant on the bus, ServiceHealth at 1 Hz
// with liveliness, Events, and a clean stop on SIGINT/SIGTERM.
//
// A service is three functions: add its options, read its config section (every key it knows; the rest are
// reported as unknown and stop the start), and run until asked to stop.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "vdt/app/logger.hpp"
#include "vdt/app/stop_signal.hpp"
#include "vdt/bus/participant.hpp"
#include "vdt/config/config.hpp"
#include "vdt/msg/reflect.hpp"

namespace vdt::runtime {

class HealthPublisher;
class EventPublisher;

class ServiceContext {
 public:
  ServiceContext(const app::Logger& log, app::StopSignal& stop, bus::Participant& bus, HealthPublisher& health,
                 EventPublisher& events);

  const app::Logger& log() const { return log_; }
  app::StopSignal& stop() { return stop_; }
  bus::Participant& bus() { return bus_; }

  // Reports a problem (DEGRADED with a reason) or its end (RUNNING); published at once.
  void set_health(msg::ServiceState state, const std::string& detail);
  // Publishes an Event from this service.
  void event(msg::Severity severity, const std::string& code, const std::string& text,
             const std::string& vehicle_id = {}, uint32_t related_sequence = 0);

 private:
  const app::Logger& log_;
  app::StopSignal& stop_;
  bus::Participant& bus_;
  HealthPublisher& health_;
  EventPublisher& events_;
};

struct ServiceDefinition {
  std::string name;         // e.g. flight-dynamics
  std::string description;  // one line for --help
  std::function<void(CLI::App&)> add_options = [](CLI::App&) {};
  // Reads the service's keys from the config root; throw config::ConfigError (Node::fail) on a bad value.
  std::function<void(const config::Node&)> configure = [](const config::Node&) {};
  // Runs until ctx.stop() is requested; returns the exit code.
  std::function<int(ServiceContext&)> run;
};

int run_service(int argc, char** argv, const ServiceDefinition& service);

}  // namespace vdt::runtime
