#pragma once
// Multicopter attitude loop (PX4 mc_att_control AttitudeControl): the thrust axis is aligned first
// (reduced attitude), yaw is blended in with a weight, rate_sp = 2 sign(qe0) qe_vec * K, rates limited.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct AttitudeControlParams {
  double roll_p = 5.0, pitch_p = 5.0, yaw_p = 2.8;  // MC_ROLL_P, MC_PITCH_P, MC_YAW_P [1/s]
  double yaw_weight = 0.4;                          // MC_YAW_WEIGHT
  double roll_rate_max = 3.839724354387525;         // 220 deg/s
  double pitch_rate_max = 3.839724354387525;
  double yaw_rate_max = 3.490658503988659;          // 200 deg/s
  static const ParamSet<AttitudeControlParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

class AttitudeControl {
 public:
  explicit AttitudeControl(const AttitudeControlParams& p);
  // Body-rate setpoint (FRD) to turn q toward q_sp; yaw_rate_ff is a NED yaw rate added about world z.
  Eigen::Vector3d update(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_sp, double yaw_rate_ff) const;
  const AttitudeControlParams& params() const { return p_; }

 private:
  AttitudeControlParams p_;
};

}  // namespace vdt::control
