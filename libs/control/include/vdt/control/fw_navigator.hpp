#pragma once
// Fixed-wing mode guidance (PX4 fw_pos_control with the navigator's loiter and mission logic, simplified):
// turns each operator mode into a path for L1 (a line or a loiter circle), an altitude with the climb-rate
// feed-forward of its motion, and an airspeed for TECS. docs/CONTROL.md, "Fixed-wing modes".
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "vdt/control/l1_guidance.hpp"
#include "vdt/control/param_table_fwd.hpp"
#include "vdt/control/tecs.hpp"
#include "vdt/control/vehicle_state.hpp"

namespace vdt::control {

struct FwNavigationParams {
  double loiter_radius_m = 150.0;  // NAV_LOITER_RAD: 25 m/s on 150 m needs 23 deg of bank, the limit is 30
  LoiterDirection loiter_direction = LoiterDirection::kClockwise;
  double velocity_deadband_mps =
      1.0;                       // a horizontal velocity command below this keeps the course, trim speed
  double target_change_m = 1.0;  // a position target that moves further is a new target (new line)
  // Velocity mode turns to a new course on a line re-locked through the aircraft every cycle, and locks it
  // for good once the ground course is this close (PX4 FW position mode locks the line when the turn is
  // over).
  double course_lock_rad = 0.08726646259971647;  // 5 deg
  static const ParamSet<FwNavigationParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

enum class FwPathKind { kLine, kLoiter };

struct FwSetpoint {
  FwPathKind kind = FwPathKind::kLine;
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // line origin or loiter centre (north, east)
  double course_rad = 0.0;                          // line direction from north
  double radius_m = 0.0;                            // loiter
  LoiterDirection direction = LoiterDirection::kClockwise;
  double altitude_m = 0.0;      // up
  double climb_rate_mps = 0.0;  // the altitude setpoint's own rate (TECS feed-forward)
  double airspeed_mps = 25.0;
};

class FwNavigator {
 public:
  FwNavigator(const FwNavigationParams& p, const TecsParams& tecs, const L1Params& l1);

  // A new mode (or fixed wing reached): the present position and `altitude_m` (NaN: the present altitude)
  // become the mode's anchor, and the aircraft flies on along `course_rad` until the mode says otherwise.
  void enter(const VehicleState& s, double course_rad, double altitude_m = kNaN);
  // Straight and level along the line locked by enter() (the front transition flies this).
  FwSetpoint locked_line() const;

  // Velocity mode: course and airspeed from the horizontal velocity, the climb rate from its down component
  // (NaN components count as zero), a yaw rate turns the course. Each course change re-locks the line
  // through the aircraft (PX4 FW position mode).
  FwSetpoint velocity(const Eigen::Vector3d& velocity_ned, double yaw_rate_rad_s, const VehicleState& s,
                      double dt);
  // Hold: loiter around the anchor at its altitude.
  FwSetpoint hold() const;
  // Position: the line from where the target was given to it, then a loiter around it. NaN target altitude:
  // the anchor's. airspeed NaN: trim.
  FwSetpoint fly_to(const Eigen::Vector3d& target_ned, double airspeed_mps, const VehicleState& s);
  // Waypoints: L1 along the legs, the next leg within the acceptance radius of the present waypoint, a loiter
  // around the last. `index` is the present target and advances.
  FwSetpoint waypoints(const std::vector<Eigen::Vector3d>& w, std::size_t& index, double airspeed_mps,
                       const VehicleState& s);

  // PX4 fixed wing accepts a waypoint within the L1 distance at the present ground speed.
  double acceptance_radius(double ground_speed) const { return l1_.l1_distance(ground_speed); }
  const FwNavigationParams& params() const { return p_; }

 private:
  FwSetpoint loiter_at(const Eigen::Vector2d& center, double altitude_m, double airspeed_mps) const;
  FwSetpoint line(const Eigen::Vector2d& origin, double course_rad, double altitude_m,
                  double airspeed_mps) const;
  double airspeed_or_trim(double airspeed_mps) const;

  FwNavigationParams p_;
  TecsParams tecs_;
  L1Guidance l1_;
  Eigen::Vector2d anchor_ = Eigen::Vector2d::Zero();
  double anchor_altitude_ = 0.0;
  // Velocity mode: the locked line and the moving altitude setpoint.
  Eigen::Vector2d line_origin_ = Eigen::Vector2d::Zero();
  double course_ = 0.0;
  double altitude_sp_ = 0.0;
  bool turning_ = false;
  bool commanded_course_valid_ = false;
  double commanded_course_ = 0.0;
  // Position and waypoint modes.
  bool target_valid_ = false;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d leg_origin_ = Eigen::Vector2d::Zero();
  bool target_reached_ = false;
  std::size_t leg_index_ = 0;
};

}  // namespace vdt::control
