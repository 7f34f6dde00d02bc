#pragma once
// The mission as PX4 stores it (MISSION_ITEM_INT as uploaded) and what the stand-in can fly of it: the
// multicopter navigation items NAV_WAYPOINT, NAV_TAKEOFF, NAV_LAND and NAV_RETURN_TO_LAUNCH in the global
// frames. Upload checks (mission_item_problem) refuse anything else, as PX4's feasibility check refuses a
// mission it cannot fly, so an accepted mission is always flown as written.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vdt/mavlink/messages_protocol.hpp"
#include "vdt/px4sim/params.hpp"

namespace vdt::px4sim {

inline constexpr std::uint16_t kMaxMissionItems = 500;  // PX4 dataman's default is larger; plenty here

// MAV_MISSION_ACCEPTED when the item can be stored and flown; else the MISSION_ACK result naming why.
mavlink::MavMissionResult mission_item_problem(const mavlink::MissionItemInt& item);

// Flat-earth projection about the local origin (Px4Params home), the inverse of GLOBAL_POSITION_INT's.
Eigen::Vector2d local_from_global(const Px4Params& p, std::int32_t lat_e7, std::int32_t lon_e7);
Eigen::Vector2d global_from_local(const Px4Params& p, const Eigen::Vector2d& north_east_m);  // degE7 (double)

// The local NED target of a navigation item; `home` (NED) is the reference of relative altitudes and the
// position used when latitude and longitude are both 0 (PX4: "current position" for LAND).
Eigen::Vector3d mission_target(const Px4Params& p, const mavlink::MissionItemInt& item, const Eigen::Vector3d& home,
                               const Eigen::Vector3d& here);

// MISSION_CURRENT.mission_state
enum class MissionState : std::uint8_t { kNoMission = 1, kNotStarted = 2, kActive = 3, kPaused = 4, kComplete = 5 };

}  // namespace vdt::px4sim
