#pragma once

// The micro-services a ground station uses beside telemetry: capabilities (AUTOPILOT_VERSION), the parameter
// protocol and the mission protocol. Fields in XML declaration order; wire order is derived (definition.hpp).

#include <algorithm>
#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>

#include "vdt/mavlink/definition.hpp"
#include "vdt/mavlink/enums.hpp"

namespace vdt::mavlink {

// MAV_PROTOCOL_CAPABILITY bits.
namespace capability {
inline constexpr std::uint64_t mission_float = 1U << 0U;
inline constexpr std::uint64_t param_float = 1U << 1U;
inline constexpr std::uint64_t mission_int = 1U << 2U;
inline constexpr std::uint64_t command_int = 1U << 3U;
inline constexpr std::uint64_t param_encode_bytewise = 1U << 4U;
inline constexpr std::uint64_t ftp = 1U << 5U;
inline constexpr std::uint64_t set_attitude_target = 1U << 6U;
inline constexpr std::uint64_t set_position_target_local_ned = 1U << 7U;
inline constexpr std::uint64_t set_position_target_global_int = 1U << 8U;
inline constexpr std::uint64_t terrain = 1U << 9U;
inline constexpr std::uint64_t flight_termination = 1U << 11U;
inline constexpr std::uint64_t compass_calibration = 1U << 12U;
inline constexpr std::uint64_t mavlink2 = 1U << 13U;
inline constexpr std::uint64_t mission_fence = 1U << 14U;
inline constexpr std::uint64_t mission_rally = 1U << 15U;
inline constexpr std::uint64_t param_encode_c_cast = 1U << 17U;
}  // namespace capability

// MAV_PARAM_TYPE (the ones a PX4 parameter can have).
enum class MavParamType : std::uint8_t { uint8 = 1, int8 = 2, uint16 = 3, int16 = 4, uint32 = 5, int32 = 6, real32 = 9 };

// MAV_MISSION_RESULT.
enum class MavMissionResult : std::uint8_t {
  accepted = 0,
  error = 1,
  unsupported_frame = 2,
  unsupported = 3,
  no_space = 4,
  invalid = 5,
  invalid_param1 = 6,
  invalid_param2 = 7,
  invalid_param3 = 8,
  invalid_param4 = 9,
  invalid_param5_x = 10,
  invalid_param6_y = 11,
  invalid_param7 = 12,
  invalid_sequence = 13,
  denied = 14,
  operation_cancelled = 15,
};

// MAV_MISSION_TYPE.
enum class MavMissionType : std::uint8_t { mission = 0, fence = 1, rally = 2, all = 255 };

// A 16-character id (param_id): not NUL-terminated when all 16 are used.
inline std::string_view id_view(const std::array<char, 16>& id) noexcept {
  const auto end = std::find(id.begin(), id.end(), '\0');
  return {id.data(), static_cast<std::size_t>(end - id.begin())};
}
inline std::array<char, 16> make_id(std::string_view s) noexcept {
  std::array<char, 16> id{};
  std::copy_n(s.begin(), std::min(s.size(), id.size()), id.begin());
  return id;
}

struct AutopilotVersion {
  static constexpr std::uint32_t kId = 148;
  static constexpr std::string_view kName = "AUTOPILOT_VERSION";
  std::uint64_t capabilities = 0;
  std::uint32_t flight_sw_version = 0;
  std::uint32_t middleware_sw_version = 0;
  std::uint32_t os_sw_version = 0;
  std::uint32_t board_version = 0;
  std::array<std::uint8_t, 8> flight_custom_version{};
  std::array<std::uint8_t, 8> middleware_custom_version{};
  std::array<std::uint8_t, 8> os_custom_version{};
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::uint64_t uid = 0;
  std::array<std::uint8_t, 18> uid2{};

  static constexpr auto fields() {
    return std::tuple{field("capabilities", &AutopilotVersion::capabilities),
                      field("flight_sw_version", &AutopilotVersion::flight_sw_version),
                      field("middleware_sw_version", &AutopilotVersion::middleware_sw_version),
                      field("os_sw_version", &AutopilotVersion::os_sw_version),
                      field("board_version", &AutopilotVersion::board_version),
                      field("flight_custom_version", &AutopilotVersion::flight_custom_version),
                      field("middleware_custom_version", &AutopilotVersion::middleware_custom_version),
                      field("os_custom_version", &AutopilotVersion::os_custom_version),
                      field("vendor_id", &AutopilotVersion::vendor_id),
                      field("product_id", &AutopilotVersion::product_id),
                      field("uid", &AutopilotVersion::uid),
                      extension_field("uid2", &AutopilotVersion::uid2)};
  }
  bool operator==(const AutopilotVersion&) const = default;
};

struct ParamRequestRead {
  static constexpr std::uint32_t kId = 20;
  static constexpr std::string_view kName = "PARAM_REQUEST_READ";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};
  std::int16_t param_index = -1;  // -1: use param_id

  static constexpr auto fields() {
    return std::tuple{field("target_system", &ParamRequestRead::target_system),
                      field("target_component", &ParamRequestRead::target_component),
                      field("param_id", &ParamRequestRead::param_id),
                      field("param_index", &ParamRequestRead::param_index)};
  }
  bool operator==(const ParamRequestRead&) const = default;
};

struct ParamRequestList {
  static constexpr std::uint32_t kId = 21;
  static constexpr std::string_view kName = "PARAM_REQUEST_LIST";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &ParamRequestList::target_system),
                      field("target_component", &ParamRequestList::target_component)};
  }
  bool operator==(const ParamRequestList&) const = default;
};

struct ParamValue {
  static constexpr std::uint32_t kId = 22;
  static constexpr std::string_view kName = "PARAM_VALUE";
  std::array<char, 16> param_id{};
  float param_value = 0;  // an integer parameter's bits, byte-wise (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE)
  MavParamType param_type = MavParamType::real32;
  std::uint16_t param_count = 0;
  std::uint16_t param_index = 0;

  static constexpr auto fields() {
    return std::tuple{field("param_id", &ParamValue::param_id), field("param_value", &ParamValue::param_value),
                      field("param_type", &ParamValue::param_type), field("param_count", &ParamValue::param_count),
                      field("param_index", &ParamValue::param_index)};
  }
  bool operator==(const ParamValue&) const = default;
};

struct ParamSet {
  static constexpr std::uint32_t kId = 23;
  static constexpr std::string_view kName = "PARAM_SET";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<char, 16> param_id{};
  float param_value = 0;
  MavParamType param_type = MavParamType::real32;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &ParamSet::target_system),
                      field("target_component", &ParamSet::target_component),
                      field("param_id", &ParamSet::param_id), field("param_value", &ParamSet::param_value),
                      field("param_type", &ParamSet::param_type)};
  }
  bool operator==(const ParamSet&) const = default;
};

struct MissionSetCurrent {
  static constexpr std::uint32_t kId = 41;
  static constexpr std::string_view kName = "MISSION_SET_CURRENT";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint16_t seq = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionSetCurrent::target_system),
                      field("target_component", &MissionSetCurrent::target_component),
                      field("seq", &MissionSetCurrent::seq)};
  }
  bool operator==(const MissionSetCurrent&) const = default;
};

struct MissionCurrent {
  static constexpr std::uint32_t kId = 42;
  static constexpr std::string_view kName = "MISSION_CURRENT";
  std::uint16_t seq = 0;
  std::uint16_t total = 0;            // UINT16_MAX: no mission
  std::uint8_t mission_state = 0;     // MISSION_STATE: 1 no mission, 2 not started, 3 active, 4 paused, 5 complete
  std::uint8_t mission_mode = 0;      // 1: the vehicle is executing the mission
  std::uint32_t mission_id = 0;
  std::uint32_t fence_id = 0;
  std::uint32_t rally_points_id = 0;

  static constexpr auto fields() {
    return std::tuple{field("seq", &MissionCurrent::seq), extension_field("total", &MissionCurrent::total),
                      extension_field("mission_state", &MissionCurrent::mission_state),
                      extension_field("mission_mode", &MissionCurrent::mission_mode),
                      extension_field("mission_id", &MissionCurrent::mission_id),
                      extension_field("fence_id", &MissionCurrent::fence_id),
                      extension_field("rally_points_id", &MissionCurrent::rally_points_id)};
  }
  bool operator==(const MissionCurrent&) const = default;
};

struct MissionRequestList {
  static constexpr std::uint32_t kId = 43;
  static constexpr std::string_view kName = "MISSION_REQUEST_LIST";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  MavMissionType mission_type = MavMissionType::mission;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionRequestList::target_system),
                      field("target_component", &MissionRequestList::target_component),
                      extension_field("mission_type", &MissionRequestList::mission_type)};
  }
  bool operator==(const MissionRequestList&) const = default;
};

struct MissionCount {
  static constexpr std::uint32_t kId = 44;
  static constexpr std::string_view kName = "MISSION_COUNT";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint16_t count = 0;
  MavMissionType mission_type = MavMissionType::mission;
  std::uint32_t opaque_id = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionCount::target_system),
                      field("target_component", &MissionCount::target_component),
                      field("count", &MissionCount::count),
                      extension_field("mission_type", &MissionCount::mission_type),
                      extension_field("opaque_id", &MissionCount::opaque_id)};
  }
  bool operator==(const MissionCount&) const = default;
};

struct MissionClearAll {
  static constexpr std::uint32_t kId = 45;
  static constexpr std::string_view kName = "MISSION_CLEAR_ALL";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  MavMissionType mission_type = MavMissionType::mission;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionClearAll::target_system),
                      field("target_component", &MissionClearAll::target_component),
                      extension_field("mission_type", &MissionClearAll::mission_type)};
  }
  bool operator==(const MissionClearAll&) const = default;
};

struct MissionItemReached {
  static constexpr std::uint32_t kId = 46;
  static constexpr std::string_view kName = "MISSION_ITEM_REACHED";
  std::uint16_t seq = 0;

  static constexpr auto fields() { return std::tuple{field("seq", &MissionItemReached::seq)}; }
  bool operator==(const MissionItemReached&) const = default;
};

struct MissionAck {
  static constexpr std::uint32_t kId = 47;
  static constexpr std::string_view kName = "MISSION_ACK";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  MavMissionResult type = MavMissionResult::accepted;
  MavMissionType mission_type = MavMissionType::mission;
  std::uint32_t opaque_id = 0;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionAck::target_system),
                      field("target_component", &MissionAck::target_component), field("type", &MissionAck::type),
                      extension_field("mission_type", &MissionAck::mission_type),
                      extension_field("opaque_id", &MissionAck::opaque_id)};
  }
  bool operator==(const MissionAck&) const = default;
};

struct MissionRequestInt {
  static constexpr std::uint32_t kId = 51;
  static constexpr std::string_view kName = "MISSION_REQUEST_INT";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint16_t seq = 0;
  MavMissionType mission_type = MavMissionType::mission;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionRequestInt::target_system),
                      field("target_component", &MissionRequestInt::target_component),
                      field("seq", &MissionRequestInt::seq),
                      extension_field("mission_type", &MissionRequestInt::mission_type)};
  }
  bool operator==(const MissionRequestInt&) const = default;
};

struct MissionItemInt {
  static constexpr std::uint32_t kId = 73;
  static constexpr std::string_view kName = "MISSION_ITEM_INT";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::uint16_t seq = 0;
  MavFrame frame = MavFrame::global;
  std::uint16_t command = 0;  // MAV_CMD (NAV_WAYPOINT 16, ...): a raw number, items carry commands we may refuse
  std::uint8_t current = 0;
  std::uint8_t autocontinue = 0;
  float param1 = 0, param2 = 0, param3 = 0, param4 = 0;
  std::int32_t x = 0;  // latitude degE7 in global frames
  std::int32_t y = 0;  // longitude degE7
  float z = 0;         // altitude m (relative to home in GLOBAL_RELATIVE_ALT_INT)
  MavMissionType mission_type = MavMissionType::mission;

  static constexpr auto fields() {
    return std::tuple{field("target_system", &MissionItemInt::target_system),
                      field("target_component", &MissionItemInt::target_component),
                      field("seq", &MissionItemInt::seq), field("frame", &MissionItemInt::frame),
                      field("command", &MissionItemInt::command), field("current", &MissionItemInt::current),
                      field("autocontinue", &MissionItemInt::autocontinue),
                      field("param1", &MissionItemInt::param1), field("param2", &MissionItemInt::param2),
                      field("param3", &MissionItemInt::param3), field("param4", &MissionItemInt::param4),
                      field("x", &MissionItemInt::x), field("y", &MissionItemInt::y), field("z", &MissionItemInt::z),
                      extension_field("mission_type", &MissionItemInt::mission_type)};
  }
  bool operator==(const MissionItemInt&) const = default;
};

// SETUP_SIGNING (256): hands a vehicle its signing key. PX4 accepts it only on its USB link; an all-zero key
// turns signing off. The payload holds the secret: never log a decoded SetupSigning.
struct SetupSigning {
  static constexpr std::uint32_t kId = 256;
  static constexpr std::string_view kName = "SETUP_SIGNING";
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
  std::array<std::uint8_t, 32> secret_key{};
  std::uint64_t initial_timestamp = 0;  // signing timestamp (10 us since 2015) the vehicle starts from

  static constexpr auto fields() {
    return std::tuple{field("target_system", &SetupSigning::target_system),
                      field("target_component", &SetupSigning::target_component),
                      field("secret_key", &SetupSigning::secret_key),
                      field("initial_timestamp", &SetupSigning::initial_timestamp)};
  }
  bool operator==(const SetupSigning&) const = default;
};

}  // namespace vdt::mavlink
