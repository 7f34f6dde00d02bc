// console: the operator's web console (docs/VR_CONSOLE.md). Serves the page, pushes the twin, the aircraft, the
// link, events and health to it over a WebSocket, and turns its validated input into OperatorCommand (a fixed
// rate while the dead-man is held, a hold when it is let go) and confirmed EngagementCommand.
#include <iostream>

#include "console_service.hpp"
#include "vdt/runtime/service.hpp"

int main(int argc, char** argv) {
  vdt::console::ConsoleConfig config;
  std::optional<int> port;
  std::optional<std::string> renderer_url;
  vdt::runtime::ServiceDefinition service;
  service.name = "console";
  service.description = "console: the operator's web console (HTTP + WebSocket on 127.0.0.1)";
  service.add_options = [&](CLI::App& cli) {
    cli.add_option("--port", port, "TCP port (0: the kernel chooses; overrides console.port)")->check(CLI::Range(0, 65535));
    cli.add_option("--renderer-url", renderer_url, "the vr-renderer's base URL shown in the page (overrides the config)");
  };
  service.configure = [&](const vdt::config::Node& root) {
    config = vdt::console::read_config(root);
    if (port) config.port = static_cast<std::uint16_t>(*port);
    if (renderer_url) config.renderer_url = *renderer_url;
    if (config.web_root.empty()) config.web_root = VDT_CONSOLE_WEB_ROOT;
    if (!std::filesystem::is_regular_file(config.web_root / "index.html"))
      throw std::invalid_argument("console: no index.html in the web root " + config.web_root.string());
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::console::ConsoleService console(ctx, config);
    std::cout << "console: http://" << config.bind_address << ":" << console.port() << "/" << std::endl;
    ctx.set_health(vdt::msg::SERVICE_STATE_RUNNING, "");
    console.run();
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
