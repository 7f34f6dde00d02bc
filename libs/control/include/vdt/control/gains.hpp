#pragma once
// Every gain and limit of the KP-2 autopilot. The defaults are the tuned KP-2 values and
// config/control/kp2_gains.yaml restates them (a test checks that the two agree).
#include <filesystem>
#include <string>

#include "vdt/config/config.hpp"
#include "vdt/control/allocator.hpp"
#include "vdt/control/attitude_control.hpp"
#include "vdt/control/fw_attitude_control.hpp"
#include "vdt/control/fw_navigator.hpp"
#include "vdt/control/l1_guidance.hpp"
#include "vdt/control/land_detector.hpp"
#include "vdt/control/position_control.hpp"
#include "vdt/control/rate_control.hpp"
#include "vdt/control/tecs.hpp"
#include "vdt/control/thrust_control.hpp"
#include "vdt/control/velocity_control.hpp"
#include "vdt/control/vtol_transition.hpp"

namespace vdt::control {

struct MulticopterGains {
  PositionControlParams position{};
  VelocityControlParams velocity{};
  ThrustControlParams thrust{};
  AttitudeControlParams attitude{};
  RateControlParams rate{{0.47, 1.0, 0.01, 0.0, 0.3},  // roll: Ixx 0.78 kg m^2, ~12 rad/s crossover
                         {1.2, 2.5, 0.02, 0.0, 0.3},   // pitch: Iyy 2.07
                         {1.8, 1.0, 0.0, 0.0, 0.3},    // yaw: Izz 1.42, reaction torque only
                         Eigen::Vector3d(20.0, 20.0, 4.0), 30.0};
  static const ParamSet<MulticopterGains>& table();
};

struct FixedWingGains {
  TecsParams tecs{};
  L1Params l1{};
  FwAttitudeParams attitude{};
  FwNavigationParams navigation{};
  RateControlParams rate{{0.4, 0.5, 0.0, 0.1, 0.3}, {0.8, 0.8, 0.0, 0.2, 0.3}, {0.8, 0.3, 0.0, 0.0, 0.3},
                         Eigen::Vector3d(20.0, 20.0, 5.0), 30.0};
  static const ParamSet<FixedWingGains>& table();
};

// A lift estimate that keeps the multicopter thrust from fighting the wing (used in every state).
struct WingLiftParams {
  double cl0 = 0.36;        // kp2.md: CL(alpha = 0)
  double cl_alpha = 4.4;    // per rad
  double cl_max = 1.05;     // stall near 10 deg
  double min_airspeed_mps = 3.0;
  static const ParamSet<WingLiftParams>& table();
  void validate() const;
};

struct ModeParams {
  double takeoff_speed_mps = 1.5;    // MPC_TKO_SPEED
  double takeoff_done_m = 0.3;       // within this of the take-off altitude (and nearly still): Takeoff -> Hold
  double land_speed_mps = 0.7;       // MPC_LAND_SPEED
  double waypoint_acceptance_m = 1.0;
  double default_speed_mps = 3.0;    // waypoints / position without a speed (the seed's firmware limit)
  double yaw_rate_max = 0.7853981633974483;  // commanded yaw rate limit (45 deg/s)
  double hold_lock_speed_mps = 0.5;          // hold after a back transition: position locked once this slow
  LandDetectorParams land_detector{};
  static const ParamSet<ModeParams>& table();
  void validate() const;
};

struct ControlGains {
  MulticopterGains mc{};
  FixedWingGains fw{};
  VtolParams vtol{};
  AllocatorParams allocation{};
  WingLiftParams lift{};
  ModeParams modes{};
  // The whole gains file as one table of tables: keys, units, bounds, rules (param_table.hpp).
  static const ParamSet<ControlGains>& table();
  void validate() const;  // throws ControlParameterError
};

// Reads a gains document (every key optional, defaults above); config::ConfigError on malformed or
// out-of-range values, naming file, line, key and the bound in the key's unit. load_control_gains_file also
// rejects keys it does not know.
ControlGains load_control_gains(const config::Node& root);
ControlGains load_control_gains_file(const std::filesystem::path& file);

// The parameter reference generated from the tables (docs/CONTROL_PARAMETERS.md, control-params-doc).
std::string control_parameters_markdown();

}  // namespace vdt::control
