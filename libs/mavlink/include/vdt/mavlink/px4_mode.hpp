#pragma once

// PX4's custom_mode word (HEARTBEAT.custom_mode, SET_MODE, DO_SET_MODE): main mode in bits 16..23, sub mode
// in bits 24..31; the low 16 bits are unused.

#include <cstdint>

namespace vdt::mavlink {

enum class Px4MainMode : std::uint8_t {
  manual = 1,
  altctl = 2,
  posctl = 3,
  auto_mode = 4,
  acro = 5,
  offboard = 6,
  stabilized = 7,
};

// Sub modes of Px4MainMode::auto_mode.
enum class Px4AutoSubMode : std::uint8_t {
  none = 0,
  ready = 1,
  takeoff = 2,
  loiter = 3,  // "Hold"
  mission = 4,
  rtl = 5,
  land = 6,
  vtol_takeoff = 10,
};

struct Px4Mode {
  Px4MainMode main = Px4MainMode::manual;
  std::uint8_t sub = 0;  // meaningful for auto_mode (Px4AutoSubMode); 0 otherwise

  constexpr bool operator==(const Px4Mode&) const = default;
  static constexpr Px4Mode of(Px4MainMode m) noexcept { return {m, 0}; }
  static constexpr Px4Mode automatic(Px4AutoSubMode s) noexcept {
    return {Px4MainMode::auto_mode, static_cast<std::uint8_t>(s)};
  }
};

constexpr std::uint32_t encode_px4_custom_mode(Px4Mode mode) noexcept {
  return (std::uint32_t{static_cast<std::uint8_t>(mode.main)} << 16U) | (std::uint32_t{mode.sub} << 24U);
}

constexpr Px4Mode decode_px4_custom_mode(std::uint32_t custom_mode) noexcept {
  return {static_cast<Px4MainMode>((custom_mode >> 16U) & 0xFFU),
          static_cast<std::uint8_t>(custom_mode >> 24U)};
}

namespace px4_mode {
inline constexpr Px4Mode offboard = Px4Mode::of(Px4MainMode::offboard);
inline constexpr Px4Mode posctl = Px4Mode::of(Px4MainMode::posctl);
inline constexpr Px4Mode auto_takeoff = Px4Mode::automatic(Px4AutoSubMode::takeoff);
inline constexpr Px4Mode auto_loiter = Px4Mode::automatic(Px4AutoSubMode::loiter);
inline constexpr Px4Mode auto_rtl = Px4Mode::automatic(Px4AutoSubMode::rtl);
inline constexpr Px4Mode auto_land = Px4Mode::automatic(Px4AutoSubMode::land);
inline constexpr Px4Mode auto_mission = Px4Mode::automatic(Px4AutoSubMode::mission);
}  // namespace px4_mode

}  // namespace vdt::mavlink
