#include "vdt/px4sim/nav_state.hpp"

namespace vdt::px4sim {

using mavlink::Px4MainMode;
using mavlink::Px4Mode;
namespace pm = mavlink::px4_mode;

std::string_view name(NavState s) noexcept {
  switch (s) {
    case NavState::kPosctl: return "Position";
    case NavState::kOffboard: return "Offboard";
    case NavState::kLoiter: return "Hold";
    case NavState::kLand: return "Land";
    case NavState::kReturn: return "Return";
    case NavState::kTakeoff: return "Takeoff";
    case NavState::kMission: return "Mission";
  }
  return "?";
}

Px4Mode px4_mode(NavState s) noexcept {
  switch (s) {
    case NavState::kPosctl: return pm::posctl;
    case NavState::kOffboard: return pm::offboard;
    case NavState::kLoiter: return pm::auto_loiter;
    case NavState::kLand: return pm::auto_land;
    case NavState::kReturn: return pm::auto_rtl;
    case NavState::kTakeoff: return pm::auto_takeoff;
    case NavState::kMission: return pm::auto_mission;
  }
  return pm::posctl;
}

std::uint32_t custom_mode(NavState s) noexcept { return mavlink::encode_px4_custom_mode(px4_mode(s)); }

std::optional<NavState> nav_state_from(Px4Mode m) noexcept {
  for (NavState s : {NavState::kPosctl, NavState::kOffboard, NavState::kLoiter, NavState::kLand,
                     NavState::kReturn, NavState::kTakeoff, NavState::kMission}) {
    if (px4_mode(s) == m) return s;
  }
  return std::nullopt;
}

}  // namespace vdt::px4sim
