#include "fly_keys.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace vdt::cli {
namespace {
double nudge(double v, double step, double limit) { return std::clamp(v + step, -limit, limit); }
}  // namespace

FlyAction FlyKeys::press(int key) {
  if (key >= 0 && key < 0x100) key = std::tolower(key);
  switch (key) {
    case 'w': case kUp: intent_.forward_mps = nudge(intent_.forward_mps, limits_.step_mps, limits_.max_horizontal_mps); break;
    case 's': case kDown: intent_.forward_mps = nudge(intent_.forward_mps, -limits_.step_mps, limits_.max_horizontal_mps); break;
    case 'd': case kRight: intent_.right_mps = nudge(intent_.right_mps, limits_.step_mps, limits_.max_horizontal_mps); break;
    case 'a': case kLeft: intent_.right_mps = nudge(intent_.right_mps, -limits_.step_mps, limits_.max_horizontal_mps); break;
    case 'r': intent_.down_mps = nudge(intent_.down_mps, -limits_.step_mps, limits_.max_vertical_mps); break;
    case 'f': intent_.down_mps = nudge(intent_.down_mps, limits_.step_mps, limits_.max_vertical_mps); break;
    case 'e': intent_.yaw_rate_radps = nudge(intent_.yaw_rate_radps, limits_.yaw_rate_step_radps, limits_.max_yaw_rate_radps); break;
    case 'q': intent_.yaw_rate_radps = nudge(intent_.yaw_rate_radps, -limits_.yaw_rate_step_radps, limits_.max_yaw_rate_radps); break;
    case ' ': intent_ = {}; break;
    case 't': intent_ = {}; return FlyAction::Takeoff;
    case 'l': intent_ = {}; return FlyAction::Land;
    case 'h': intent_ = {}; return FlyAction::Hold;
    case 'x': return FlyAction::TransitionFw;
    case 'c': return FlyAction::TransitionMc;
    case 27: case 3: return FlyAction::Quit;  // Esc, Ctrl-C in raw mode
    default: return FlyAction::None;
  }
  return FlyAction::SendVelocity;
}

msg::Vector3 FlyKeys::velocity_ned(double yaw_rad) const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  msg::Vector3 v;
  v.x(c * intent_.forward_mps - s * intent_.right_mps);
  v.y(s * intent_.forward_mps + c * intent_.right_mps);
  v.z(intent_.down_mps);
  return v;
}

const char* fly_key_help() {
  return "w/s fwd/back  a/d left/right  r/f up/down  q/e yaw  space stop  t takeoff  l land  h hold  "
         "x to fixed-wing  c to multicopter  Esc quit";
}

}  // namespace vdt::cli
