// The keyboard mapping of `vdt fly`, kept free of terminals and the bus so it can be tested: keys change
// the operator's intent (velocity relative to the heading, climb, yaw rate) or ask for a discrete command.
#pragma once

#include <optional>

#include "vdt/msg/reflect.hpp"

namespace vdt::cli {

struct FlyLimits {
  double step_mps = 0.5;          // one key press changes a velocity by this much
  double max_horizontal_mps = 3.0;  // the seed's firmware limit
  double max_vertical_mps = 1.5;
  double yaw_rate_step_radps = 0.1;
  double max_yaw_rate_radps = 0.8;
};

// Velocity in the vehicle's heading frame: forward, right, down.
struct FlyIntent {
  double forward_mps = 0;
  double right_mps = 0;
  double down_mps = 0;
  double yaw_rate_radps = 0;
};

enum class FlyAction { None, SendVelocity, Takeoff, Land, Hold, TransitionFw, TransitionMc, Quit };

class FlyKeys {
 public:
  explicit FlyKeys(FlyLimits limits = {}) : limits_(limits) {}
  // Applies one key (a byte, or one of the arrow codes below) and says what to send.
  FlyAction press(int key);
  const FlyIntent& intent() const { return intent_; }
  // The intent as a NED velocity for a vehicle heading yaw_rad.
  msg::Vector3 velocity_ned(double yaw_rad) const;

  static constexpr int kUp = 0x100, kDown = 0x101, kLeft = 0x102, kRight = 0x103;

 private:
  FlyLimits limits_;
  FlyIntent intent_;
};

// Help text for the keys, one line.
const char* fly_key_help();

}  // namespace vdt::cli
