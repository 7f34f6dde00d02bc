#pragma once
// L1 lateral guidance (PX4 ECL_L1_Pos_Controller): roll setpoint from the angle between the ground velocity
// and the line to a reference point one L1 distance ahead on the path (straight line), or a PD law on the
// distance from a circle plus its centripetal acceleration (loiter, navigate_loiter).
#include <Eigen/Core>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct L1Params {
  double period_s = 15.0;  // FW_L1_PERIOD
  double damping = 0.75;   // FW_L1_DAMPING
  double roll_max_rad = 0.5235987755982988;  // 30 deg
  static const ParamSet<L1Params>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

struct L1Output {
  double roll_rad = 0.0;
  double cross_track_m =
      0.0;  // line: signed, right of the path positive; loiter: distance outside the circle
  double lateral_acc_mps2 = 0.0;
  bool circle_mode = false;  // loiter: on the circle (false while capturing it from outside)
};

// Loiter direction seen from above (NED: north up, east right); clockwise turns right.
enum class LoiterDirection : int { kClockwise = 1, kCounterClockwise = -1 };

class L1Guidance {
 public:
  explicit L1Guidance(const L1Params& p);
  // Follows the line through `origin` (NE) with course `course_rad` from the north.
  L1Output follow_line(const Eigen::Vector2d& origin, double course_rad, const Eigen::Vector2d& position,
                       const Eigen::Vector2d& ground_velocity) const;
  // Circles `center` (NE) at `radius_m`: captures the circle from inside or outside (PX4 navigate_loiter).
  L1Output loiter(const Eigen::Vector2d& center, double radius_m, LoiterDirection direction,
                  const Eigen::Vector2d& position, const Eigen::Vector2d& ground_velocity) const;
  // The L1 distance at this ground speed (also PX4's waypoint acceptance radius in fixed wing).
  double l1_distance(double ground_speed) const;
  const L1Params& params() const { return p_; }

 private:
  double roll_for(double lateral_acc) const;
  L1Params p_;
};

}  // namespace vdt::control
