#include "vdt/console/config.hpp"

#include <numbers>

namespace vdt::console {

bool is_loopback(const std::string& a) { return a.rfind("127.", 0) == 0 || a == "::1" || a == "localhost"; }

ConsoleConfig read_config(const config::Node& root) {
  ConsoleConfig c;
  const auto section = root.find("console");
  if (!section) return c;
  const auto& s = *section;
  c.vehicle_id = s.get<std::string>("vehicle_id", c.vehicle_id);
  if (c.vehicle_id.empty() || c.vehicle_id.size() > 32) s.child("vehicle_id").fail("1..32 characters (the bus key)");
  c.operator_id = s.get<std::string>("operator_id", c.operator_id);
  if (c.operator_id.empty() || c.operator_id.size() > 32) s.child("operator_id").fail("1..32 characters");
  c.allow_remote = s.get<bool>("allow_remote", false);
  c.bind_address = s.get<std::string>("bind_address", c.bind_address);
  if (!is_loopback(c.bind_address) && !c.allow_remote)
    s.child("bind_address").fail(c.bind_address + " is not a loopback address; set allow_remote: true to serve other hosts");
  c.port = static_cast<std::uint16_t>(s.get_in("port", 0, 65535, c.port));
  if (s.has("web_root")) c.web_root = s.get_path("web_root");
  c.renderer_url = s.get<std::string>("renderer_url", c.renderer_url);
  if (!c.renderer_url.empty() && c.renderer_url.rfind("http://", 0) != 0)
    s.child("renderer_url").fail("must start with http://");
  c.command_rate_hz = s.get_in("command_rate_hz", 2.0, 100.0, c.command_rate_hz);
  c.input_timeout_s = s.get_in("input_timeout_s", 0.05, 2.0, c.input_timeout_s);
  c.status_rate_hz = s.get_in("status_rate_hz", 1.0, 60.0, c.status_rate_hz);
  c.stale_after_s = s.get_in("stale_after_s", 0.05, 10.0, c.stale_after_s);
  c.link_stale_after_s = s.get_in("link_stale_after_s", 0.5, 30.0, c.link_stale_after_s);
  c.takeoff_altitude_m = s.get_in("takeoff_altitude_m", 1.0, 120.0, c.takeoff_altitude_m);
  c.confirm_timeout_s = s.get_in("confirm_timeout_s", 1.0, 120.0, c.confirm_timeout_s);
  c.max_messages_per_s = s.get_in("max_messages_per_s", 1.0, 1000.0, c.max_messages_per_s);
  c.message_burst = s.get_in("message_burst", 1.0, 1000.0, c.message_burst);
  c.protocol.max_message_bytes = static_cast<std::size_t>(s.get_in("max_message_bytes", 256, 65536, 4096));
  if (auto l = s.find("limits")) {
    c.limits.max_horizontal_mps = l->get_in("max_horizontal_speed_mps", 0.1, 30.0, c.limits.max_horizontal_mps);
    c.limits.max_vertical_mps = l->get_in("max_vertical_speed_mps", 0.1, 10.0, c.limits.max_vertical_mps);
    c.limits.max_yaw_rate_radps = l->get_degrees("max_yaw_rate_deg_s", 1.0, 180.0, c.limits.max_yaw_rate_radps);
  }
  return c;
}

}  // namespace vdt::console
