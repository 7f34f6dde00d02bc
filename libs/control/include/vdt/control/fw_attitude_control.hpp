#pragma once
// Fixed-wing attitude loop (PX4 fw_att_control): first-order roll and pitch tracking with time constants,
// coordinated-turn yaw rate, Euler rates converted to body rates.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

struct FwAttitudeParams {
  double roll_time_constant_s = 0.4;   // FW_R_TC
  double pitch_time_constant_s = 0.4;  // FW_P_TC
  double roll_rate_max = 1.0471975511965976;   // 60 deg/s
  double pitch_rate_max = 0.7853981633974483;  // 45 deg/s
  double yaw_rate_max = 0.7853981633974483;
  static const ParamSet<FwAttitudeParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

class FwAttitudeControl {
 public:
  explicit FwAttitudeControl(const FwAttitudeParams& p);
  Eigen::Vector3d update(const Eigen::Quaterniond& q, double roll_sp, double pitch_sp, double airspeed) const;
  const FwAttitudeParams& params() const { return p_; }

 private:
  FwAttitudeParams p_;
};

}  // namespace vdt::control
