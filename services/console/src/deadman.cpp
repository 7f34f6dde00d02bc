#include "vdt/console/deadman.hpp"

#include <cmath>
#include <random>

namespace vdt::console {

std::optional<std::string> DeadmanStreamer::input(std::uint64_t owner, const InputMessage& m, double heading_rad,
                                                  double now_s) {
  if (held_ && owner != owner_) return std::string("another console holds the stick");
  if (!m.deadman) {
    if (held_) {
      held_ = false;
      hold_pending_ = true;
      hold_reason_ = "dead-man released";
    }
    return std::nullopt;
  }
  held_ = true;
  owner_ = owner;
  last_input_s_ = now_s;
  const double fwd = m.forward * limits_.max_horizontal_mps, right = m.right * limits_.max_horizontal_mps;
  double north = fwd * std::cos(heading_rad) - right * std::sin(heading_rad);
  double east = fwd * std::sin(heading_rad) + right * std::cos(heading_rad);
  const double h = std::hypot(north, east);
  if (h > limits_.max_horizontal_mps) {  // a diagonal stick is no faster than a straight one
    north *= limits_.max_horizontal_mps / h;
    east *= limits_.max_horizontal_mps / h;
  }
  demand_ = {north, east, -m.up * limits_.max_vertical_mps, m.yaw * limits_.max_yaw_rate_radps, m.seq, m.client_time_ms};
  return std::nullopt;
}

void DeadmanStreamer::drop(std::uint64_t owner, double) {
  if (held_ && owner == owner_) {
    held_ = false;
    hold_pending_ = true;
    hold_reason_ = "console connection closed";
  }
}

StreamTick DeadmanStreamer::tick(double now_s) {
  StreamTick t;
  if (held_ && now_s - last_input_s_ > timeout_s_) {
    held_ = false;
    hold_pending_ = true;
    hold_reason_ = "no input from the page for " + std::to_string(static_cast<int>((now_s - last_input_s_) * 1000)) + " ms";
  }
  if (held_) {
    t.kind = StreamTick::Kind::velocity;
    t.velocity = demand_;
  } else if (hold_pending_) {
    hold_pending_ = false;
    t.kind = StreamTick::Kind::hold;
    t.reason = hold_reason_;
  }
  return t;
}

std::string ConfirmationBook::request(std::uint64_t owner, Engagement action, double now_s) {
  std::random_device rd;
  static constexpr char hex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 24; ++i) token += hex[rd() % 16];
  pending_ = Pending{token, owner, action, now_s + expiry_s_};
  return token;
}

Engagement ConfirmationBook::confirm(std::uint64_t owner, const std::string& token, double now_s) {
  if (!pending_ || pending_->token != token) throw ProtocolError("no engagement request with this token");
  if (pending_->owner != owner) throw ProtocolError("the engagement was requested by another console");
  if (now_s > pending_->expires_s) {
    pending_.reset();
    throw ProtocolError("the confirmation came too late; request again");
  }
  const auto a = pending_->action;
  pending_.reset();
  return a;
}

void ConfirmationBook::cancel(std::uint64_t owner, const std::string& token) {
  if (pending_ && pending_->token == token && pending_->owner == owner) pending_.reset();
}

}  // namespace vdt::console
