#include "console_service.hpp"

#include <cmath>
#include <thread>

#include "static_files.hpp"
#include "vdt/msg/json.hpp"
#include "vdt/runtime/health.hpp"

namespace vdt::console {
namespace {

using Json = msg::Json;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

double yaw_of(const msg::Quaternion& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

// The state as the page shows it: the message as JSON plus what the page would otherwise compute.
Json state_json(const msg::VehicleState& s, double age_s, bool stale) {
  Json j = msg::to_json(s);
  const auto& q = s.attitude();
  const double roll = std::atan2(2.0 * (q.w() * q.x() + q.y() * q.z()), 1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));
  const double pitch = std::asin(std::clamp(2.0 * (q.w() * q.y() - q.z() * q.x()), -1.0, 1.0));
  j["derived"] = {{"roll_deg", roll * kDeg},
                  {"pitch_deg", pitch * kDeg},
                  {"heading_deg", std::fmod(yaw_of(q) * kDeg + 360.0, 360.0)},
                  {"altitude_m", -s.position_ned_m().z()},
                  {"ground_speed_mps", std::hypot(s.velocity_ned_mps().x(), s.velocity_ned_mps().y())},
                  {"climb_mps", -s.velocity_ned_mps().z()},
                  {"front_tilt_deg", s.front_tilt_rad() * kDeg},
                  {"age_s", age_s},
                  {"stale", stale}};
  return j;
}

}  // namespace

ConsoleService::ConsoleService(runtime::ServiceContext& ctx, const ConsoleConfig& config)
    : ctx_(ctx),
      config_(config),
      streamer_(config.limits, config.input_timeout_s),
      confirmations_(config.confirm_timeout_s),
      commands_(ctx.bus(), bus::topics::operator_command),
      engagements_(ctx.bus(), bus::topics::engagement_command),
      server_(config.bind_address, config.port) {
  const auto vehicle = config_.vehicle_id;
  const auto on_state = [this, vehicle](Seen& seen) {
    return [this, vehicle, &seen](const msg::VehicleState& s, const bus::SampleMeta& m) {
      if (!m.valid_data || vehicle != s.vehicle_id().c_str()) return;
      std::lock_guard lock(mutex_);
      seen.state = s;
      seen.at = Clock::now();
    };
  };
  twin_reader_ = std::make_unique<bus::FilteredReader<msg::VehicleState>>(
      ctx.bus(), bus::topics::twin_state, std::vector<std::string>{vehicle}, on_state(twin_));
  physical_reader_ = std::make_unique<bus::FilteredReader<msg::VehicleState>>(
      ctx.bus(), bus::topics::physical_state, std::vector<std::string>{vehicle}, on_state(physical_));
  link_reader_ = std::make_unique<bus::FilteredReader<msg::LinkStatus>>(
      ctx.bus(), bus::topics::link_status, std::vector<std::string>{vehicle},
      [this, vehicle](const msg::LinkStatus& l, const bus::SampleMeta& m) {
        if (!m.valid_data || vehicle != l.vehicle_id().c_str()) return;
        std::lock_guard lock(mutex_);
        link_ = l;
        link_at_ = Clock::now();
      });
  health_reader_ = std::make_unique<bus::Reader<msg::ServiceHealth>>(
      ctx.bus(), bus::topics::service_health, [this](const msg::ServiceHealth& h, const bus::SampleMeta& m) {
        std::lock_guard lock(mutex_);
        if (!m.valid_data) {
          // Disposed (clean stop) or the writer is gone; the key alone names the instance.
          auto it = health_.find(h.instance_id().c_str());
          if (it != health_.end()) it->second.alive = false;
          return;
        }
        health_[h.instance_id().c_str()] = {h, true, Clock::now()};
      });
  event_reader_ = std::make_unique<bus::Reader<msg::Event>>(
      ctx.bus(), bus::topics::event, [this](const msg::Event& e, const bus::SampleMeta& m) {
        if (!m.valid_data) return;
        Json j = msg::to_json(e);
        j["type"] = "event";
        server_.broadcast_text("/ws", j.dump());
      });

  web::WebSocketHandlers ws;
  ws.max_message_bytes = std::max<std::size_t>(config_.protocol.max_message_bytes * 4, 16384);
  ws.on_open = [this](const web::SessionPtr& s, const web::Request& r) {
    {
      std::lock_guard lock(mutex_);
      connections_.emplace(s->id(), Connection{RateLimiter(config_.max_messages_per_s, config_.message_burst)});
    }
    ctx_.log().info("console.connected", {{"session", s->id()}, {"remote", r.remote}});
    s->send_text(hello_json());
  };
  ws.on_message = [this](const web::SessionPtr& s, std::string&& text, bool binary) { on_message(s, std::move(text), binary); };
  ws.on_close = [this](const web::SessionPtr& s) {
    std::optional<StreamTick> hold;
    {
      std::lock_guard lock(mutex_);
      connections_.erase(s->id());
      streamer_.drop(s->id(), now_s());
      const auto t = streamer_.tick(now_s());
      if (t.kind == StreamTick::Kind::hold) hold = t;
    }
    if (hold) publish_tick(*hold);
    ctx_.log().info("console.disconnected", {{"session", s->id()}});
  };
  server_.websocket("/ws", std::move(ws));
  server_.handle("/status.json", [this](const web::Request&) { return web::Response::json(status_json()); });
  const auto root = config_.web_root;
  server_.fallback([root](const web::Request& r) { return serve_static(root, r); });
  server_.start();
  ctx_.log().info("console.listening", {{"url", "http://" + config_.bind_address + ":" + std::to_string(server_.port()) + "/"},
                                        {"web_root", config_.web_root.string()},
                                        {"renderer", config_.renderer_url}});
}

ConsoleService::~ConsoleService() {
  server_.stop();
  // A console that goes away while the stick is held leaves the vehicle holding, not flying the last input.
  std::optional<StreamTick> hold;
  {
    std::lock_guard lock(mutex_);
    if (streamer_.held()) {
      streamer_.drop(streamer_.owner(), now_s());
      hold = streamer_.tick(now_s());
    }
  }
  if (hold) publish_tick(*hold);
  commands_.wait_for_acknowledgments(std::chrono::milliseconds(500));
}

double ConsoleService::now_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

std::string ConsoleService::hello_json() const {
  Json j = {{"type", "hello"},
            {"vehicle_id", config_.vehicle_id},
            {"operator_id", config_.operator_id},
            {"renderer_url", config_.renderer_url},
            {"command_rate_hz", config_.command_rate_hz},
            {"input_timeout_s", config_.input_timeout_s},
            {"stale_after_s", config_.stale_after_s},
            {"takeoff_altitude_m", config_.takeoff_altitude_m},
            {"confirm_timeout_s", config_.confirm_timeout_s},
            {"max_message_bytes", config_.protocol.max_message_bytes},
            {"limits",
             {{"max_horizontal_speed_mps", config_.limits.max_horizontal_mps},
              {"max_vertical_speed_mps", config_.limits.max_vertical_mps},
              {"max_yaw_rate_deg_s", config_.limits.max_yaw_rate_radps * kDeg}}}};
  return j.dump();
}

void ConsoleService::refuse(const web::SessionPtr& s, const std::string& reason, const std::string& what) {
  {
    std::lock_guard lock(mutex_);
    ++refused_total_;
    if (auto it = connections_.find(s->id()); it != connections_.end()) ++it->second.refused;
  }
  ctx_.log().warn("console.refused", {{"session", s->id()}, {"reason", reason}});
  Json j = {{"type", "refused"}, {"reason", reason}};
  if (!what.empty()) j["what"] = what;
  s->send_text(j.dump());
}

void ConsoleService::on_message(const web::SessionPtr& s, std::string&& text, bool binary) {
  if (binary) return refuse(s, "binary messages are not accepted; send JSON text");
  {
    std::lock_guard lock(mutex_);
    auto it = connections_.find(s->id());
    if (it == connections_.end()) return;
    if (!it->second.limiter.allow(now_s())) {
      ++refused_total_;
      ++it->second.refused;
      // Not answered one by one: a flood would be answered with a flood.
      if (it->second.refused % 50 == 1)
        s->send_text(Json({{"type", "refused"}, {"reason", "too many messages: at most " +
                                                           std::to_string(static_cast<int>(config_.max_messages_per_s)) +
                                                           " per second"}}).dump());
      return;
    }
  }
  BrowserMessage m;
  try {
    m = parse_browser_message(text, config_.protocol);
  } catch (const ProtocolError& e) {
    return refuse(s, e.what());
  }
  if (auto* in = std::get_if<InputMessage>(&m)) {
    std::optional<StreamTick> now_tick;
    std::optional<std::string> error;
    {
      std::lock_guard lock(mutex_);
      const double heading = twin_.state ? yaw_of(twin_.state->attitude()) : 0.0;
      const bool was_held = streamer_.held();
      error = streamer_.input(s->id(), *in, heading, now_s());
      // The first command of a press and the hold of a release go out at once, not at the next tick.
      if (!error && was_held != streamer_.held()) now_tick = streamer_.tick(now_s());
    }
    if (error) return refuse(s, *error, "input");
    if (now_tick) publish_tick(*now_tick);
    return;
  }
  if (auto* a = std::get_if<ActionMessage>(&m)) return publish_action(a->action, a->altitude_m, s);
  if (auto* r = std::get_if<EngageRequest>(&m)) {
    std::string token;
    {
      std::lock_guard lock(mutex_);
      token = confirmations_.request(s->id(), r->action, now_s());
    }
    s->send_text(Json({{"type", "confirm"}, {"token", token}, {"action", to_string(r->action)},
                       {"expires_s", config_.confirm_timeout_s}}).dump());
    return;
  }
  if (auto* c = std::get_if<EngageConfirm>(&m)) {
    Engagement e;
    try {
      std::lock_guard lock(mutex_);
      e = confirmations_.confirm(s->id(), c->token, now_s());
    } catch (const ProtocolError& err) {
      return refuse(s, err.what(), "engage_confirm");
    }
    return publish_engagement(e, s);
  }
  if (auto* c = std::get_if<EngageCancel>(&m)) {
    std::lock_guard lock(mutex_);
    confirmations_.cancel(s->id(), c->token);
    return;
  }
  if (auto* p = std::get_if<Ping>(&m)) {
    s->send_text(Json({{"type", "pong"}, {"t", p->t}, {"server_ns", runtime::wall_clock_ns()}}).dump());
  }
}

void ConsoleService::publish_tick(const StreamTick& t) {
  msg::OperatorCommand c;
  c.vehicle_id(config_.vehicle_id);
  c.operator_id(config_.operator_id);
  c.stamp_ns(runtime::wall_clock_ns());
  if (t.kind == StreamTick::Kind::velocity) {
    c.kind(msg::COMMAND_KIND_VELOCITY);
    msg::Vector3 v;
    v.x(t.velocity.north_mps);
    v.y(t.velocity.east_mps);
    v.z(t.velocity.down_mps);
    c.velocity_ned_mps(v);
    c.yaw_mode(t.velocity.yaw_rate_radps != 0.0 ? msg::YAW_MODE_RATE : msg::YAW_MODE_HOLD);
    c.yaw_rate_radps(t.velocity.yaw_rate_radps);
  } else if (t.kind == StreamTick::Kind::hold) {
    c.kind(msg::COMMAND_KIND_HOLD);
    c.yaw_mode(msg::YAW_MODE_HOLD);
    ctx_.log().info("console.hold", {{"reason", t.reason}});
  } else {
    return;
  }
  {
    std::lock_guard lock(mutex_);
    c.sequence_number(++sequence_);
    ++commands_sent_;
  }
  commands_.write(c);
}

void ConsoleService::publish_action(Action a, double altitude_m, const web::SessionPtr& s) {
  msg::OperatorCommand c;
  c.vehicle_id(config_.vehicle_id);
  c.operator_id(config_.operator_id);
  c.stamp_ns(runtime::wall_clock_ns());
  c.yaw_mode(msg::YAW_MODE_HOLD);
  switch (a) {
    case Action::takeoff:
      c.kind(msg::COMMAND_KIND_TAKEOFF);
      c.takeoff_altitude_m(altitude_m > 0 ? altitude_m : config_.takeoff_altitude_m);
      break;
    case Action::land: c.kind(msg::COMMAND_KIND_LAND); break;
    case Action::hold: c.kind(msg::COMMAND_KIND_HOLD); break;
    case Action::transition_fw: c.kind(msg::COMMAND_KIND_TRANSITION_FW); break;
    case Action::transition_mc: c.kind(msg::COMMAND_KIND_TRANSITION_MC); break;
  }
  std::uint32_t seq = 0;
  {
    std::lock_guard lock(mutex_);
    if (streamer_.held() && a != Action::hold)
      return refuse(s, "release the dead-man before " + to_string(a), "action");
    seq = ++sequence_;
    ++commands_sent_;
  }
  c.sequence_number(seq);
  const bool ok = commands_.write(c);
  ctx_.event(msg::SEVERITY_INFO, "console.action", "operator " + config_.operator_id + ": " + to_string(a),
             config_.vehicle_id, seq);
  s->send_text(Json({{"type", "ack"}, {"what", to_string(a)}, {"sequence", seq}, {"ok", ok}}).dump());
}

void ConsoleService::publish_engagement(Engagement e, const web::SessionPtr& s) {
  msg::EngagementCommand c;
  c.vehicle_id(config_.vehicle_id);
  c.operator_id(config_.operator_id);
  c.stamp_ns(runtime::wall_clock_ns());
  c.action(e == Engagement::engage           ? msg::ENGAGEMENT_ACTION_ENGAGE
           : e == Engagement::disengage_hold ? msg::ENGAGEMENT_ACTION_DISENGAGE_HOLD
                                             : msg::ENGAGEMENT_ACTION_DISENGAGE_LAND);
  std::uint32_t seq = 0;
  {
    std::lock_guard lock(mutex_);
    seq = ++engagement_sequence_;
  }
  c.sequence_number(seq);
  const bool ok = engagements_.write(c);
  ctx_.event(msg::SEVERITY_NOTICE, "console.engagement", "operator " + config_.operator_id + " confirmed " + to_string(e),
             config_.vehicle_id, seq);
  s->send_text(Json({{"type", "ack"}, {"what", to_string(e)}, {"sequence", seq}, {"ok", ok},
                     {"readers", engagements_.matched_readers()}}).dump());
}

std::string ConsoleService::status_json() {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  const auto age = [&](Clock::time_point t) { return std::chrono::duration<double>(now - t).count(); };
  Json j = {{"type", "state"}, {"vehicle_id", config_.vehicle_id}, {"server_ns", runtime::wall_clock_ns()}};
  const double twin_age = twin_.state ? age(twin_.at) : -1;
  const bool twin_stale = !twin_.state || twin_age > config_.stale_after_s;
  j["twin"] = twin_.state ? state_json(*twin_.state, twin_age, twin_stale) : Json(nullptr);
  j["twin_stale"] = twin_stale;
  const double phys_age = physical_.state ? age(physical_.at) : -1;
  j["physical"] = physical_.state ? state_json(*physical_.state, phys_age, phys_age > config_.stale_after_s) : Json(nullptr);
  const double link_age = link_ ? age(link_at_) : -1;
  j["link"] = link_ ? msg::to_json(*link_) : Json(nullptr);
  j["link_age_s"] = link_age;
  j["link_stale"] = !link_ || link_age > config_.link_stale_after_s || !link_->link_up();
  Json health = Json::array();
  for (const auto& [id, h] : health_) {
    const double a = age(h.at);
    health.push_back({{"instance_id", id},
                      {"service", h.health.service().c_str()},
                      {"state", std::string(msg::reflect::enum_name(h.health.state()))},
                      {"detail", h.health.detail().c_str()},
                      {"alive", h.alive && a < 3.0},
                      {"age_s", a}});
  }
  j["health"] = health;
  j["deadman"] = streamer_.held();
  j["commands_sent"] = commands_sent_;
  j["refused"] = refused_total_;
  j["engagement_readers"] = engagements_.matched_readers();
  j["command_readers"] = commands_.matched_readers();
  return j.dump();
}

void ConsoleService::run() {
  const auto command_period = std::chrono::duration<double>(1.0 / config_.command_rate_hz);
  const auto status_period = std::chrono::duration<double>(1.0 / config_.status_rate_hz);
  auto next_command = Clock::now();
  auto next_status = Clock::now();
  while (!ctx_.stop().stop_requested()) {
    const auto now = Clock::now();
    if (now >= next_command) {
      StreamTick t;
      {
        std::lock_guard lock(mutex_);
        t = streamer_.tick(now_s());
      }
      publish_tick(t);
      next_command += std::chrono::duration_cast<Clock::duration>(command_period);
      if (next_command < now) next_command = now;  // after a stall, no burst of catch-up commands
    }
    if (now >= next_status) {
      server_.broadcast_text("/ws", status_json());
      next_status += std::chrono::duration_cast<Clock::duration>(status_period);
      if (next_status < now) next_status = now;
    }
    ctx_.stop().wait_for(std::min(next_command, next_status) - Clock::now());
  }
}

}  // namespace vdt::console
