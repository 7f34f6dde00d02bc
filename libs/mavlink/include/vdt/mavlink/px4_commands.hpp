#pragma once

// PX4 mode switching by command: COMMAND_LONG DO_SET_MODE with p1 = CUSTOM_MODE_ENABLED (| SAFETY_ARMED when
// armed), p2 = main mode, p3 = sub mode.

#include <cstdint>
#include <optional>

#include "vdt/mavlink/enums.hpp"
#include "vdt/mavlink/messages_command.hpp"
#include "vdt/mavlink/px4_mode.hpp"

namespace vdt::mavlink {

constexpr CommandLong make_px4_set_mode(Px4Mode mode, bool armed, std::uint8_t target_system,
                                        std::uint8_t target_component) noexcept {
  CommandLong c{};
  c.target_system = target_system;
  c.target_component = target_component;
  c.command = MavCmd::do_set_mode;
  c.param1 = static_cast<float>(mode_flag::custom_mode_enabled | (armed ? mode_flag::safety_armed : 0U));
  c.param2 = static_cast<float>(static_cast<std::uint8_t>(mode.main));
  c.param3 = static_cast<float>(mode.sub);
  return c;
}

// The mode a DO_SET_MODE command asks for, or nullopt if it is not one (wrong command, custom mode flag not
// set, or main/sub mode parameters that are not small non-negative integers).
constexpr std::optional<Px4Mode> px4_mode_from_command(const CommandLong& c) noexcept {
  if (c.command != MavCmd::do_set_mode) {
    return std::nullopt;
  }
  const auto is_byte = [](float v) {
    return v >= 0.0F && v <= 255.0F && static_cast<float>(static_cast<int>(v)) == v;
  };
  if (!is_byte(c.param1) || !is_byte(c.param2) || !is_byte(c.param3)) {
    return std::nullopt;
  }
  if ((static_cast<unsigned>(c.param1) & mode_flag::custom_mode_enabled) == 0) {
    return std::nullopt;
  }
  return Px4Mode{static_cast<Px4MainMode>(static_cast<std::uint8_t>(c.param2)),
                 static_cast<std::uint8_t>(c.param3)};
}

}  // namespace vdt::mavlink
