// Checks an OperatorCommand before the twin applies it: every number finite, a known kind, and inside the
// operating envelope. A command that fails is never applied; the reason goes back on the Event topic.
#pragma once

#include <optional>
#include <string>

#include "vdt/msg/reflect.hpp"

namespace vdt::twin {

struct Envelope {
  double max_speed_mps = 30.0;        // any commanded velocity or waypoint speed
  double max_climb_mps = 5.0;         // |vz| of a velocity command
  double max_altitude_m = 120.0;      // above the origin, for positions, waypoints and takeoff
  double max_distance_m = 5000.0;     // horizontal distance of positions and waypoints from the origin
  double max_yaw_rate_radps = 1.5;
};

// The reason the command must be rejected, or nothing when it may be applied.
std::optional<std::string> check_command(const msg::OperatorCommand& c, const Envelope& envelope);

}  // namespace vdt::twin
