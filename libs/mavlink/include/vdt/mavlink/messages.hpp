#pragma once

// All typed messages and the table of their framing facts.

#include <array>

#include "vdt/mavlink/message_table.hpp"
#include "vdt/mavlink/messages_command.hpp"
#include "vdt/mavlink/messages_protocol.hpp"
#include "vdt/mavlink/messages_state.hpp"
#include "vdt/mavlink/messages_system.hpp"

namespace vdt::mavlink {

template <Message... M>
struct MessageList {
  static constexpr std::size_t size = sizeof...(M);
};

using CommonMessages =
    MessageList<Heartbeat, SysStatus, SystemTime, Ping, SetMode, Attitude, AttitudeQuaternion,
                LocalPositionNed, GlobalPositionInt, VfrHud, CommandInt, CommandLong, CommandAck,
                SetPositionTargetLocalNed, PositionTargetLocalNed, HighresImu, Timesync, BatteryStatus,
                HomePosition, ExtendedSysState, Statustext, Odometry, AutopilotVersion, ParamRequestRead,
                ParamRequestList, ParamValue, ParamSet, MissionSetCurrent, MissionCurrent, MissionRequestList,
                MissionCount, MissionClearAll, MissionItemReached, MissionAck, MissionRequestInt, MissionItemInt,
                SetupSigning>;

template <Message... M>
constexpr auto make_message_infos(MessageList<M...> /*list*/) {
  return make_message_infos<M...>();
}

inline constexpr auto kCommonMessageInfos = make_message_infos(CommonMessages{});
inline constexpr MessageTable kCommonMessages{kCommonMessageInfos};

// Calls f(M{}) - a default-constructed tag - for every message type of a list; used by generic tools and
// tests.
template <Message... M, class F>
constexpr void for_each_message(MessageList<M...> /*list*/, F&& f) {
  (f(M{}), ...);
}

}  // namespace vdt::mavlink
