#pragma once
// L1 lateral guidance (PX4 ECL_L1_Pos_Controller, straight-line case): roll setpoint from the angle between
// the ground velocity and the line to a reference point one L1 distance ahead on the path.
#include <Eigen/Core>

namespace vdt::control {

struct L1Params {
  double period_s = 15.0;  // FW_L1_PERIOD
  double damping = 0.75;   // FW_L1_DAMPING
  double roll_max_rad = 0.5235987755982988;  // 30 deg
  void validate() const;
};

struct L1Output {
  double roll_rad = 0.0;
  double cross_track_m = 0.0;  // signed, right of the path positive
  double lateral_acc_mps2 = 0.0;
};

class L1Guidance {
 public:
  explicit L1Guidance(const L1Params& p);
  // Follows the line through `origin` (NE) with course `course_rad` from the north.
  L1Output follow_line(const Eigen::Vector2d& origin, double course_rad, const Eigen::Vector2d& position,
                       const Eigen::Vector2d& ground_velocity) const;
  const L1Params& params() const { return p_; }

 private:
  L1Params p_;
};

}  // namespace vdt::control
