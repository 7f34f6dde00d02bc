#pragma once

// System-level messages. Fields are listed in the XML's declaration order; wire order is derived
// (definition.hpp).

#include <algorithm>
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "vdt/mavlink/definition.hpp"
#include "vdt/mavlink/enums.hpp"

namespace vdt::mavlink {

struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  static constexpr std::string_view kName = "HEARTBEAT";
  MavType type = MavType::generic;
  MavAutopilot autopilot = MavAutopilot::generic;
  std::uint8_t base_mode = 0;  // mode_flag bits
  std::uint32_t custom_mode = 0;
  MavState system_status = MavState::uninit;
  std::uint8_t mavlink_version = 3;  // XML type uint8_t_mavlink_version, hashed as uint8_t

  static constexpr auto fields() {
    return std::tuple{field("type", &Heartbeat::type),
                      field("autopilot", &Heartbeat::autopilot),
                      field("base_mode", &Heartbeat::base_mode),
                      field("custom_mode", &Heartbeat::custom_mode),
                      field("system_status", &Heartbeat::system_status),
                      field("mavlink_version", &Heartbeat::mavlink_version)};
  }
  bool operator==(const Heartbeat&) const = default;
};

struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  static constexpr std::string_view kName = "SYS_STATUS";
  std::uint32_t onboard_control_sensors_present = 0;
  std::uint32_t onboard_control_sensors_enabled = 0;
  std::uint32_t onboard_control_sensors_health = 0;
  std::uint16_t load = 0;             // d%
  std::uint16_t voltage_battery = 0;  // mV
  std::int16_t current_battery = 0;   // cA, -1 unknown
  std::int8_t battery_remaining = 0;  // %, -1 unknown
  std::uint16_t drop_rate_comm = 0;   // c%
  std::uint16_t errors_comm = 0;
  std::uint16_t errors_count1 = 0;
  std::uint16_t errors_count2 = 0;
  std::uint16_t errors_count3 = 0;
  std::uint16_t errors_count4 = 0;
  std::uint32_t onboard_control_sensors_present_extended = 0;
  std::uint32_t onboard_control_sensors_enabled_extended = 0;
  std::uint32_t onboard_control_sensors_health_extended = 0;

  static constexpr auto fields() {
    return std::tuple{field("onboard_control_sensors_present", &SysStatus::onboard_control_sensors_present),
                      field("onboard_control_sensors_enabled", &SysStatus::onboard_control_sensors_enabled),
                      field("onboard_control_sensors_health", &SysStatus::onboard_control_sensors_health),
                      field("load", &SysStatus::load),
                      field("voltage_battery", &SysStatus::voltage_battery),
                      field("current_battery", &SysStatus::current_battery),
                      field("battery_remaining", &SysStatus::battery_remaining),
                      field("drop_rate_comm", &SysStatus::drop_rate_comm),
                      field("errors_comm", &SysStatus::errors_comm),
                      field("errors_count1", &SysStatus::errors_count1),
                      field("errors_count2", &SysStatus::errors_count2),
                      field("errors_count3", &SysStatus::errors_count3),
                      field("errors_count4", &SysStatus::errors_count4),
                      extension_field("onboard_control_sensors_present_extended",
                                      &SysStatus::onboard_control_sensors_present_extended),
                      extension_field("onboard_control_sensors_enabled_extended",
                                      &SysStatus::onboard_control_sensors_enabled_extended),
                      extension_field("onboard_control_sensors_health_extended",
                                      &SysStatus::onboard_control_sensors_health_extended)};
  }
  bool operator==(const SysStatus&) const = default;
};

struct SystemTime {
  static constexpr std::uint32_t kId = 2;
  static constexpr std::string_view kName = "SYSTEM_TIME";
  std::uint64_t time_unix_usec = 0;
  std::uint32_t time_boot_ms = 0;

  static constexpr auto fields() {
    return std::tuple{field("time_unix_usec", &SystemTime::time_unix_usec),
                      field("time_boot_ms", &SystemTime::time_boot_ms)};
  }
  bool operator==(const SystemTime&) const = default;
};

struct Ping {
  static constexpr std::uint32_t kId = 4;
  static constexpr std::string_view kName = "PING";
  std::uint64_t time_usec = 0;
  std::uint32_t seq = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  static constexpr auto fields() {
    return std::tuple{field("time_usec", &Ping::time_usec), field("seq", &Ping::seq),
                      field("target_system", &Ping::target_system),
                      field("target_component", &Ping::target_component)};
  }
  bool operator==(const Ping&) const = default;
};

struct SetMode {
  static constexpr std::uint32_t kId = 11;
  static constexpr std::string_view kName = "SET_MODE";
  std::uint8_t target_system = 0;
  std::uint8_t base_mode = 0;
  std::uint32_t custom_mode = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &SetMode::target_system),
                      field("base_mode", &SetMode::base_mode), field("custom_mode", &SetMode::custom_mode)};
  }
  bool operator==(const SetMode&) const = default;
};

// tc1 == 0 marks a request; the responder copies ts1 and fills tc1 with its own time (ns).
struct Timesync {
  static constexpr std::uint32_t kId = 111;
  static constexpr std::string_view kName = "TIMESYNC";
  std::int64_t tc1 = 0;
  std::int64_t ts1 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  static constexpr auto fields() {
    return std::tuple{field("tc1", &Timesync::tc1), field("ts1", &Timesync::ts1),
                      extension_field("target_system", &Timesync::target_system),
                      extension_field("target_component", &Timesync::target_component)};
  }
  bool operator==(const Timesync&) const = default;
};

struct BatteryStatus {
  static constexpr std::uint32_t kId = 147;
  static constexpr std::string_view kName = "BATTERY_STATUS";
  std::uint8_t id = 0;
  std::uint8_t battery_function = 0;
  std::uint8_t type = 0;
  std::int16_t temperature = 0;              // cdegC, INT16_MAX unknown
  std::array<std::uint16_t, 10> voltages{};  // mV, UINT16_MAX unused
  std::int16_t current_battery = 0;          // cA
  std::int32_t current_consumed = 0;         // mAh
  std::int32_t energy_consumed = 0;          // hJ
  std::int8_t battery_remaining = 0;         // %
  std::int32_t time_remaining = 0;           // s
  std::uint8_t charge_state = 0;
  std::array<std::uint16_t, 4> voltages_ext{};
  std::uint8_t mode = 0;
  std::uint32_t fault_bitmask = 0;

  static constexpr auto fields() {
    return std::tuple{field("id", &BatteryStatus::id),
                      field("battery_function", &BatteryStatus::battery_function),
                      field("type", &BatteryStatus::type),
                      field("temperature", &BatteryStatus::temperature),
                      field("voltages", &BatteryStatus::voltages),
                      field("current_battery", &BatteryStatus::current_battery),
                      field("current_consumed", &BatteryStatus::current_consumed),
                      field("energy_consumed", &BatteryStatus::energy_consumed),
                      field("battery_remaining", &BatteryStatus::battery_remaining),
                      extension_field("time_remaining", &BatteryStatus::time_remaining),
                      extension_field("charge_state", &BatteryStatus::charge_state),
                      extension_field("voltages_ext", &BatteryStatus::voltages_ext),
                      extension_field("mode", &BatteryStatus::mode),
                      extension_field("fault_bitmask", &BatteryStatus::fault_bitmask)};
  }
  bool operator==(const BatteryStatus&) const = default;
};

struct HomePosition {
  static constexpr std::uint32_t kId = 242;
  static constexpr std::string_view kName = "HOME_POSITION";
  std::int32_t latitude = 0;   // degE7
  std::int32_t longitude = 0;  // degE7
  std::int32_t altitude = 0;   // mm MSL
  float x = 0, y = 0, z = 0;   // m, local NED
  std::array<float, 4> q{};    // w, x, y, z
  float approach_x = 0, approach_y = 0, approach_z = 0;
  std::uint64_t time_usec = 0;

  static constexpr auto fields() {
    return std::tuple{field("latitude", &HomePosition::latitude),
                      field("longitude", &HomePosition::longitude),
                      field("altitude", &HomePosition::altitude),
                      field("x", &HomePosition::x),
                      field("y", &HomePosition::y),
                      field("z", &HomePosition::z),
                      field("q", &HomePosition::q),
                      field("approach_x", &HomePosition::approach_x),
                      field("approach_y", &HomePosition::approach_y),
                      field("approach_z", &HomePosition::approach_z),
                      extension_field("time_usec", &HomePosition::time_usec)};
  }
  bool operator==(const HomePosition&) const = default;
};

struct ExtendedSysState {
  static constexpr std::uint32_t kId = 245;
  static constexpr std::string_view kName = "EXTENDED_SYS_STATE";
  MavVtolState vtol_state = MavVtolState::undefined;
  MavLandedState landed_state = MavLandedState::undefined;

  static constexpr auto fields() {
    return std::tuple{field("vtol_state", &ExtendedSysState::vtol_state),
                      field("landed_state", &ExtendedSysState::landed_state)};
  }
  bool operator==(const ExtendedSysState&) const = default;
};

struct Statustext {
  static constexpr std::uint32_t kId = 253;
  static constexpr std::string_view kName = "STATUSTEXT";
  MavSeverity severity = MavSeverity::emergency;
  std::array<char, 50> text{};  // not NUL-terminated when all 50 are used
  std::uint16_t id = 0;
  std::uint8_t chunk_seq = 0;

  // The text up to the first NUL or the full 50 characters.
  [[nodiscard]] std::string_view text_view() const noexcept {
    const auto end = std::find(text.begin(), text.end(), '\0');
    return {text.data(), static_cast<std::size_t>(end - text.begin())};
  }
  // Copies at most 50 characters; the rest is zero-filled (the zeros are then truncated on the wire).
  void set_text(std::string_view s) noexcept {
    text.fill('\0');
    std::copy_n(s.begin(), std::min(s.size(), text.size()), text.begin());
  }

  static constexpr auto fields() {
    return std::tuple{field("severity", &Statustext::severity), field("text", &Statustext::text),
                      extension_field("id", &Statustext::id),
                      extension_field("chunk_seq", &Statustext::chunk_seq)};
  }
  bool operator==(const Statustext&) const = default;
};

}  // namespace vdt::mavlink
