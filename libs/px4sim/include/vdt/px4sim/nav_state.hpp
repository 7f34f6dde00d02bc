#pragma once
// PX4 navigation states the stand-in implements and their HEARTBEAT custom_mode.
#include <cstdint>
#include <optional>
#include <string_view>

#include "vdt/mavlink/px4_mode.hpp"

namespace vdt::px4sim {

enum class NavState : std::uint8_t { kPosctl, kOffboard, kLoiter, kLand, kReturn, kTakeoff, kMission };

std::string_view name(NavState s) noexcept;  // PX4's names: "Position", "Offboard", "Hold", ...
mavlink::Px4Mode px4_mode(NavState s) noexcept;
std::uint32_t custom_mode(NavState s) noexcept;
// The state a DO_SET_MODE main/sub pair asks for; nullopt for modes the stand-in cannot fly.
std::optional<NavState> nav_state_from(mavlink::Px4Mode m) noexcept;

}  // namespace vdt::px4sim
