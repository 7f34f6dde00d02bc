// The console's configuration (config/console.yaml, section console). Every value is checked; a bad one stops
// the start with file, line, key and reason.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "vdt/config/config.hpp"
#include "vdt/console/deadman.hpp"
#include "vdt/console/protocol.hpp"

namespace vdt::console {

struct ConsoleConfig {
  std::string vehicle_id = "kp2-1";
  std::string operator_id = "console";
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 8080;
  bool allow_remote = false;          // needed to bind anything but a loopback address
  std::filesystem::path web_root;     // the page's files; empty: the source tree's services/console/web
  std::string renderer_url;           // e.g. http://127.0.0.1:8090 (the page opens its WebSocket); empty: none
  double command_rate_hz = 20.0;
  double input_timeout_s = 0.3;       // dead-man input older than this: hold
  double status_rate_hz = 10.0;
  double stale_after_s = 0.5;         // twin state older than this is shown stale
  double link_stale_after_s = 2.0;    // LinkStatus (2 Hz) older than this is shown stale
  double takeoff_altitude_m = 10.0;
  double confirm_timeout_s = 10.0;
  double max_messages_per_s = 60.0;
  double message_burst = 30.0;
  StickLimits limits;
  ProtocolLimits protocol;
};

ConsoleConfig read_config(const config::Node& root);
bool is_loopback(const std::string& address);

}  // namespace vdt::console
