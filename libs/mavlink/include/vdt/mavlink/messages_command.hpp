#pragma once

// Commands and setpoints. Fields in XML declaration order; wire order is derived (definition.hpp).

#include <cstdint>
#include <string_view>
#include <tuple>

#include "vdt/mavlink/definition.hpp"
#include "vdt/mavlink/enums.hpp"

namespace vdt::mavlink {

struct CommandInt {
  static constexpr std::uint32_t kId = 75;
  static constexpr std::string_view kName = "COMMAND_INT";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  MavFrame frame = MavFrame::global;
  MavCmd command{};
  std::uint8_t current = 0;
  std::uint8_t autocontinue = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  std::int32_t x = 0;  // degE7 in global frames
  std::int32_t y = 0;
  float z = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &CommandInt::target_system),
                      field("target_component", &CommandInt::target_component),
                      field("frame", &CommandInt::frame),
                      field("command", &CommandInt::command),
                      field("current", &CommandInt::current),
                      field("autocontinue", &CommandInt::autocontinue),
                      field("param1", &CommandInt::param1),
                      field("param2", &CommandInt::param2),
                      field("param3", &CommandInt::param3),
                      field("param4", &CommandInt::param4),
                      field("x", &CommandInt::x),
                      field("y", &CommandInt::y),
                      field("z", &CommandInt::z)};
  }
  bool operator==(const CommandInt&) const = default;
};

struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  static constexpr std::string_view kName = "COMMAND_LONG";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  MavCmd command{};
  std::uint8_t confirmation = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0, param5 = 0, param6 = 0, param7 = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &CommandLong::target_system),
                      field("target_component", &CommandLong::target_component),
                      field("command", &CommandLong::command),
                      field("confirmation", &CommandLong::confirmation),
                      field("param1", &CommandLong::param1),
                      field("param2", &CommandLong::param2),
                      field("param3", &CommandLong::param3),
                      field("param4", &CommandLong::param4),
                      field("param5", &CommandLong::param5),
                      field("param6", &CommandLong::param6),
                      field("param7", &CommandLong::param7)};
  }
  bool operator==(const CommandLong&) const = default;
};

struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  static constexpr std::string_view kName = "COMMAND_ACK";
  MavCmd command{};
  MavResult result = MavResult::accepted;
  std::uint8_t progress = 0;
  std::int32_t result_param2 = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  static constexpr auto fields() {
    return std::tuple{field("command", &CommandAck::command),
                      field("result", &CommandAck::result),
                      extension_field("progress", &CommandAck::progress),
                      extension_field("result_param2", &CommandAck::result_param2),
                      extension_field("target_system", &CommandAck::target_system),
                      extension_field("target_component", &CommandAck::target_component)};
  }
  bool operator==(const CommandAck&) const = default;
};

struct SetPositionTargetLocalNed {
  static constexpr std::uint32_t kId = 84;
  static constexpr std::string_view kName = "SET_POSITION_TARGET_LOCAL_NED";
  std::uint32_t time_boot_ms = 0;
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  MavFrame coordinate_frame = MavFrame::local_ned;
  std::uint16_t type_mask = 0;  // typemask bits: set = ignore
  float x = 0, y = 0, z = 0;
  float vx = 0, vy = 0, vz = 0;
  float afx = 0, afy = 0, afz = 0;
  float yaw = 0, yaw_rate = 0;

  static constexpr auto fields() {
    return std::tuple{field("time_boot_ms", &SetPositionTargetLocalNed::time_boot_ms),
                      field("target_system", &SetPositionTargetLocalNed::target_system),
                      field("target_component", &SetPositionTargetLocalNed::target_component),
                      field("coordinate_frame", &SetPositionTargetLocalNed::coordinate_frame),
                      field("type_mask", &SetPositionTargetLocalNed::type_mask),
                      field("x", &SetPositionTargetLocalNed::x),
                      field("y", &SetPositionTargetLocalNed::y),
                      field("z", &SetPositionTargetLocalNed::z),
                      field("vx", &SetPositionTargetLocalNed::vx),
                      field("vy", &SetPositionTargetLocalNed::vy),
                      field("vz", &SetPositionTargetLocalNed::vz),
                      field("afx", &SetPositionTargetLocalNed::afx),
                      field("afy", &SetPositionTargetLocalNed::afy),
                      field("afz", &SetPositionTargetLocalNed::afz),
                      field("yaw", &SetPositionTargetLocalNed::yaw),
                      field("yaw_rate", &SetPositionTargetLocalNed::yaw_rate)};
  }
  bool operator==(const SetPositionTargetLocalNed&) const = default;
};

struct PositionTargetLocalNed {
  static constexpr std::uint32_t kId = 85;
  static constexpr std::string_view kName = "POSITION_TARGET_LOCAL_NED";
  std::uint32_t time_boot_ms = 0;
  MavFrame coordinate_frame = MavFrame::local_ned;
  std::uint16_t type_mask = 0;
  float x = 0, y = 0, z = 0;
  float vx = 0, vy = 0, vz = 0;
  float afx = 0, afy = 0, afz = 0;
  float yaw = 0, yaw_rate = 0;

  static constexpr auto fields() {
    return std::tuple{field("time_boot_ms", &PositionTargetLocalNed::time_boot_ms),
                      field("coordinate_frame", &PositionTargetLocalNed::coordinate_frame),
                      field("type_mask", &PositionTargetLocalNed::type_mask),
                      field("x", &PositionTargetLocalNed::x),
                      field("y", &PositionTargetLocalNed::y),
                      field("z", &PositionTargetLocalNed::z),
                      field("vx", &PositionTargetLocalNed::vx),
                      field("vy", &PositionTargetLocalNed::vy),
                      field("vz", &PositionTargetLocalNed::vz),
                      field("afx", &PositionTargetLocalNed::afx),
                      field("afy", &PositionTargetLocalNed::afy),
                      field("afz", &PositionTargetLocalNed::afz),
                      field("yaw", &PositionTargetLocalNed::yaw),
                      field("yaw_rate", &PositionTargetLocalNed::yaw_rate)};
  }
  bool operator==(const PositionTargetLocalNed&) const = default;
};

}  // namespace vdt::mavlink
