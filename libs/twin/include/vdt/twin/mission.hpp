// The seed's mission, flown by one twin in lockstep: take-off and climb, front transition, cruise along
// waypoints with a climb and a descent, back transition, landing. Each phase starts when the previous one is
// done (altitude reached, transition complete, last waypoint near, on the ground), with a timeout, so the
// same mission and the same autopilot fly on any AeroDB and the differences are the aerodynamics'.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vdt/aero/aerodb.hpp"
#include "vdt/control/gains.hpp"

namespace vdt::twin {

struct MissionPlan {
  double takeoff_altitude_m = 30.0;
  std::vector<std::array<double, 3>> cruise_waypoints_ned{{600, 0, -40}, {1400, 0, -40}, {2000, 0, -25}};
  double cruise_speed_mps = 0.0;   // 0: the autopilot's default
  double waypoint_reached_m = 80.0;
  double phase_timeout_s = 90.0;
  double sample_period_s = 0.1;
  double control_rate_hz = 500.0;
};

enum class MissionPhase { kTakeoff, kFrontTransition, kCruise, kBackTransition, kLanding, kLanded, kFailed };
std::string_view name(MissionPhase p) noexcept;

struct MissionSample {
  double t_s, altitude_m, pitch_rad, airspeed_mps, aero_pitch_moment_nm, north_m;
  MissionPhase phase;
};

struct MissionResult {
  std::string label;
  std::vector<MissionSample> samples;
  std::vector<double> phase_start_s;  // per phase reached, in order
  MissionPhase end = MissionPhase::kFailed;
  std::string failure;                // why, when end is kFailed
};

MissionResult fly_mission(std::shared_ptr<const aero::AeroDb> aerodb, const std::string& label,
                          const control::ControlGains& gains, const MissionPlan& plan = {});

}  // namespace vdt::twin
