// d2p-gateway: streams each twin to its aircraft as SET_POSITION_TARGET_LOCAL_NED at the stream rate (PX4
// Offboard), brings the aircraft's telemetry back as the physical VehicleState, and stops the flow (Hold) when
// the twin goes stale or unhealthy. See docs/D2P_GATEWAY.md.
#include "vdt/d2p_gateway/gateway.hpp"
#include "vdt/runtime/service.hpp"

namespace {

vdt::msg::Severity to_msg(vdt::d2p::EventSeverity s) {
  switch (s) {
    case vdt::d2p::EventSeverity::info: return vdt::msg::SEVERITY_INFO;
    case vdt::d2p::EventSeverity::warning: return vdt::msg::SEVERITY_WARNING;
    case vdt::d2p::EventSeverity::error: return vdt::msg::SEVERITY_ERROR;
    case vdt::d2p::EventSeverity::critical: return vdt::msg::SEVERITY_CRITICAL;
  }
  return vdt::msg::SEVERITY_INFO;
}

}  // namespace

int main(int argc, char** argv) {
  vdt::d2p_gateway::GatewayConfig config;
  vdt::runtime::ServiceDefinition service;
  service.name = "d2p-gateway";
  service.description = "d2p-gateway: streams the twin to the aircraft over MAVLink (PX4 Offboard) and its telemetry back";
  service.configure = [&](const vdt::config::Node& root) { config = vdt::d2p_gateway::read_config(root); };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::d2p_gateway::GatewayHooks hooks;
    hooks.event = [&ctx](vdt::d2p::EventSeverity s, const std::string& code, const std::string& text,
                         const std::string& vehicle) { ctx.event(to_msg(s), code, text, vehicle); };
    hooks.log = [&ctx](const std::string& what) { ctx.log().info("d2p", {{"what", what}}); };
    vdt::d2p_gateway::Gateway gateway(ctx.bus(), config, hooks);
    for (std::size_t i = 0; i < config.vehicles.size(); ++i) {
      ctx.log().info("d2p.vehicle", {{"vehicle_id", config.vehicles[i].vehicle_id},
                                     {"aircraft", vdt::mavlink_router::to_string(config.vehicles[i].aircraft)},
                                     {"local", gateway.local_endpoint(i)}});
    }
    ctx.set_health(vdt::msg::SERVICE_STATE_RUNNING, "");
    gateway.run(ctx.stop().token());
    const auto st = gateway.stats();
    ctx.log().info("d2p.stopped", {{"ticks", st.ticks}, {"overruns", st.overruns}, {"send_failures", st.send_failures}});
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
