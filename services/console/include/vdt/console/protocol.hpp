// What the console's page may send over its WebSocket, and the checks every message passes before anything
// reaches the bus: size, JSON, a known type, every field known, of the right type and within range. A message
// that fails is refused with a reason naming the field; nothing of it is used.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>

namespace vdt::console {

class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Stick input, each axis in [-1, 1] (forward, right, up, yaw rate to the right), sent at the page's rate
// while the dead-man key or button is held, and once with deadman false when it is released.
struct InputMessage {
  std::uint32_t seq = 0;
  bool deadman = false;
  double forward = 0, right = 0, up = 0, yaw = 0;
  double client_time_ms = 0;  // the page's clock when the input was sampled (latency measurement); 0 if absent
};

enum class Action { takeoff, land, hold, transition_fw, transition_mc };
std::string to_string(Action a);

struct ActionMessage {
  Action action = Action::hold;
  double altitude_m = 0;  // takeoff only; 0 = the configured default
};

enum class Engagement { engage, disengage_hold, disengage_land };
std::string to_string(Engagement e);

struct EngageRequest {
  Engagement action = Engagement::engage;
};
struct EngageConfirm {
  std::string token;
};
struct EngageCancel {
  std::string token;
};
struct Ping {
  double t = 0;
};
struct ViewMessage {  // passed to the renderer's own socket by the page; accepted here for the record only
  std::string view;
};

using BrowserMessage = std::variant<InputMessage, ActionMessage, EngageRequest, EngageConfirm, EngageCancel, Ping>;

struct ProtocolLimits {
  std::size_t max_message_bytes = 4096;
  double takeoff_altitude_min_m = 1.0;
  double takeoff_altitude_max_m = 120.0;
};

// Parses and checks one text message; throws ProtocolError with the reason.
BrowserMessage parse_browser_message(std::string_view text, const ProtocolLimits& limits = {});

// Token bucket per connection: `rate_per_s` sustained, `burst` at once.
class RateLimiter {
 public:
  RateLimiter(double rate_per_s, double burst) : rate_(rate_per_s), burst_(burst), tokens_(burst) {}
  // True when one more message may pass at time now_s.
  bool allow(double now_s);

 private:
  double rate_, burst_, tokens_;
  double last_s_ = -1;
};

}  // namespace vdt::console
