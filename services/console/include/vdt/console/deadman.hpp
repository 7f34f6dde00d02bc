// The dead-man rule of the console: velocity commands go out at a fixed rate only while the operator holds the
// dead-man key or button and the page keeps reporting it (input younger than the timeout). Letting go, a page
// that goes quiet or a closed connection ends the stream with one hold command. One connection at a time holds
// the stick.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vdt/console/protocol.hpp"

namespace vdt::console {

struct StickLimits {
  double max_horizontal_mps = 3.0;
  double max_vertical_mps = 1.5;
  double max_yaw_rate_radps = 0.785;
};

struct VelocityDemand {
  double north_mps = 0, east_mps = 0, down_mps = 0, yaw_rate_radps = 0;
  std::uint32_t input_seq = 0;
  double client_time_ms = 0;
};

struct StreamTick {
  enum class Kind { none, velocity, hold } kind = Kind::none;
  VelocityDemand velocity;
  std::string reason;  // why a hold was sent
};

class DeadmanStreamer {
 public:
  DeadmanStreamer(StickLimits limits, double input_timeout_s) : limits_(limits), timeout_s_(input_timeout_s) {}

  // An input from connection `owner`; heading_rad turns the stick (forward/right) into north/east. Returns
  // an error text when another connection holds the stick.
  std::optional<std::string> input(std::uint64_t owner, const InputMessage& m, double heading_rad, double now_s);
  // The connection went away.
  void drop(std::uint64_t owner, double now_s);
  // Called at the command rate: what to publish now.
  StreamTick tick(double now_s);
  bool held() const { return held_; }
  std::uint64_t owner() const { return owner_; }

 private:
  StickLimits limits_;
  double timeout_s_;
  bool held_ = false;
  bool hold_pending_ = false;
  std::string hold_reason_;
  std::uint64_t owner_ = 0;
  double last_input_s_ = 0;
  VelocityDemand demand_;
};

// Engagement needs two steps: a request gets a token, and only a confirmation with that token from the same
// connection, before it expires, sends the EngagementCommand.
class ConfirmationBook {
 public:
  explicit ConfirmationBook(double expiry_s) : expiry_s_(expiry_s) {}
  std::string request(std::uint64_t owner, Engagement action, double now_s);
  // The action confirmed, or a ProtocolError naming why not.
  Engagement confirm(std::uint64_t owner, const std::string& token, double now_s);
  void cancel(std::uint64_t owner, const std::string& token);
  double expiry_s() const { return expiry_s_; }

 private:
  struct Pending {
    std::string token;
    std::uint64_t owner = 0;
    Engagement action = Engagement::engage;
    double expires_s = 0;
  };
  double expiry_s_;
  std::optional<Pending> pending_;
};

}  // namespace vdt::console
