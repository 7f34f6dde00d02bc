#include "vdt/console/protocol.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace vdt::console {
namespace {

using nlohmann::json;

void only_fields(const json& j, const std::set<std::string>& allowed, const std::string& type) {
  for (const auto& [k, v] : j.items())
    if (!allowed.count(k)) throw ProtocolError("unknown field '" + k + "' in a '" + type + "' message");
}

double number(const json& j, const std::string& key, double lo, double hi, std::optional<double> fallback = {}) {
  const auto it = j.find(key);
  if (it == j.end()) {
    if (fallback) return *fallback;
    throw ProtocolError("missing field '" + key + "'");
  }
  if (!it->is_number()) throw ProtocolError("field '" + key + "' must be a number");
  const double v = it->get<double>();
  if (!std::isfinite(v) || v < lo || v > hi)
    throw ProtocolError("field '" + key + "' = " + it->dump() + " is outside [" + json(lo).dump() + ", " + json(hi).dump() + "]");
  return v;
}

std::string text(const json& j, const std::string& key, std::size_t max_size) {
  const auto it = j.find(key);
  if (it == j.end()) throw ProtocolError("missing field '" + key + "'");
  if (!it->is_string()) throw ProtocolError("field '" + key + "' must be a string");
  auto s = it->get<std::string>();
  if (s.empty() || s.size() > max_size) throw ProtocolError("field '" + key + "' must have 1.." + std::to_string(max_size) + " characters");
  return s;
}

}  // namespace

std::string to_string(Action a) {
  switch (a) {
    case Action::takeoff: return "takeoff";
    case Action::land: return "land";
    case Action::hold: return "hold";
    case Action::transition_fw: return "transition_fw";
    case Action::transition_mc: return "transition_mc";
  }
  return "hold";
}

std::string to_string(Engagement e) {
  switch (e) {
    case Engagement::engage: return "engage";
    case Engagement::disengage_hold: return "disengage_hold";
    case Engagement::disengage_land: return "disengage_land";
  }
  return "engage";
}

BrowserMessage parse_browser_message(std::string_view raw, const ProtocolLimits& limits) {
  if (raw.size() > limits.max_message_bytes)
    throw ProtocolError("message of " + std::to_string(raw.size()) + " bytes; at most " +
                        std::to_string(limits.max_message_bytes));
  json j = json::parse(raw, nullptr, false);
  if (j.is_discarded()) throw ProtocolError("not JSON");
  if (!j.is_object()) throw ProtocolError("not a JSON object");
  const auto type_it = j.find("type");
  if (type_it == j.end() || !type_it->is_string()) throw ProtocolError("missing string field 'type'");
  const std::string type = type_it->get<std::string>();
  if (type == "input") {
    only_fields(j, {"type", "seq", "deadman", "forward", "right", "up", "yaw", "t"}, type);
    InputMessage m;
    m.seq = static_cast<std::uint32_t>(number(j, "seq", 0, 4294967295.0));
    const auto d = j.find("deadman");
    if (d == j.end() || !d->is_boolean()) throw ProtocolError("field 'deadman' must be true or false");
    m.deadman = d->get<bool>();
    m.forward = number(j, "forward", -1, 1);
    m.right = number(j, "right", -1, 1);
    m.up = number(j, "up", -1, 1);
    m.yaw = number(j, "yaw", -1, 1);
    m.client_time_ms = number(j, "t", 0, 1e16, 0.0);
    return m;
  }
  if (type == "action") {
    only_fields(j, {"type", "action", "altitude_m"}, type);
    const auto a = text(j, "action", 32);
    ActionMessage m;
    if (a == "takeoff") m.action = Action::takeoff;
    else if (a == "land") m.action = Action::land;
    else if (a == "hold") m.action = Action::hold;
    else if (a == "transition_fw") m.action = Action::transition_fw;
    else if (a == "transition_mc") m.action = Action::transition_mc;
    else throw ProtocolError("unknown action '" + a + "' (takeoff, land, hold, transition_fw, transition_mc)");
    if (j.contains("altitude_m")) {
      if (m.action != Action::takeoff) throw ProtocolError("'altitude_m' belongs to takeoff only");
      m.altitude_m = number(j, "altitude_m", limits.takeoff_altitude_min_m, limits.takeoff_altitude_max_m);
    }
    return m;
  }
  if (type == "engage_request") {
    only_fields(j, {"type", "action"}, type);
    const auto a = text(j, "action", 32);
    EngageRequest m;
    if (a == "engage") m.action = Engagement::engage;
    else if (a == "disengage_hold") m.action = Engagement::disengage_hold;
    else if (a == "disengage_land") m.action = Engagement::disengage_land;
    else throw ProtocolError("unknown engagement action '" + a + "' (engage, disengage_hold, disengage_land)");
    return m;
  }
  if (type == "engage_confirm" || type == "engage_cancel") {
    only_fields(j, {"type", "token"}, type);
    const auto t = text(j, "token", 64);
    if (type == "engage_confirm") return EngageConfirm{t};
    return EngageCancel{t};
  }
  if (type == "ping") {
    only_fields(j, {"type", "t"}, type);
    return Ping{number(j, "t", 0, 1e16)};
  }
  throw ProtocolError("unknown message type '" + type.substr(0, 32) + "'");
}

bool RateLimiter::allow(double now_s) {
  if (last_s_ >= 0) tokens_ = std::min(burst_, tokens_ + (now_s - last_s_) * rate_);
  last_s_ = now_s;
  if (tokens_ < 1.0) return false;
  tokens_ -= 1.0;
  return true;
}

}  // namespace vdt::console
