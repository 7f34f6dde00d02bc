// A minimal service on the runtime, for the integration tests: it answers every OperatorCommand with an Event
// carrying the command's sequence number, so a test can see a sample cross the bus both ways between processes.
#include "vdt/bus/reader.hpp"
#include "vdt/runtime/service.hpp"

int main(int argc, char** argv) {
  std::string reply_code = "probe.command";
  vdt::runtime::ServiceDefinition service;
  service.name = "runtime-probe";
  service.description = "test fixture: answers operator commands with events";
  service.configure = [&](const vdt::config::Node& root) {
    if (auto probe = root.find("probe")) reply_code = probe->get<std::string>("reply_code", reply_code);
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::bus::Reader<vdt::msg::OperatorCommand> commands(
        ctx.bus(), vdt::bus::topics::operator_command,
        [&](const vdt::msg::OperatorCommand& c, const vdt::bus::SampleMeta& meta) {
          if (!meta.valid_data) return;
          ctx.event(vdt::msg::SEVERITY_INFO, reply_code, "command received", c.vehicle_id().c_str(),
                    c.sequence_number());
        });
    while (!ctx.stop().wait_for(std::chrono::milliseconds(100))) {
    }
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
