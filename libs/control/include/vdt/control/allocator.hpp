#pragma once
// Control allocation for the KP-2 (docs/CONTROL.md, "Allocation"): a weighted pseudo-inverse of the
// effectiveness matrix of the four rotors (tilt-dependent axes) and the three equivalent surfaces, with
// sequential desaturation, and the inversion of the propeller model from thrust to throttle.
#include <Eigen/Core>
#include <array>
#include <limits>

#include "vdt/control/param_table_fwd.hpp"
#include "vdt/control/rate_control.hpp"
#include "vdt/control/vehicle_state.hpp"
#include "vdt/propulsion/motor.hpp"
#include "vdt/propulsion/propeller.hpp"
#include "vdt/propulsion/propulsion_system.hpp"
#include "vdt/vehicle/kp2_model.hpp"

namespace vdt::control {

struct AllocatorParams {
  double aileron_max_rad = 0.3490658503988659;   // 20 deg of the 25 deg servo travel
  double elevator_max_rad = 0.3490658503988659;  // 20 deg
  double rudder_max_rad = 0.08726646259971647;   // 5 deg: what the ruddervators have left around the elevator
  // Largest difference between the left and right front tilt used for yaw (PX4 tilt servos with yaw
  // authority, CA_SV_TL*_CT); 0 turns the differential tilt off.
  double differential_tilt_max_rad = 0.17453292519943295;  // 10 deg
  // Control derivatives per rad (the KP-2 AeroDB at alpha = beta = 0, 25 m/s; checked by a test).
  double cl_delta_a = -0.167;
  double cm_delta_e = -1.41;
  double cn_delta_r = -0.0529;
  double wing_area_m2 = 0.8544;  // seed paper reference area
  double span_m = 2.0;
  double chord_m = 0.2995;
  static const ParamSet<AllocatorParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

// Virtual control rows: roll, pitch, yaw moment [N m], body x and z force [N].
using VirtualControl = Eigen::Matrix<double, 5, 1>;
// Actuators: thrust of FR, RL, FL, RR as a fraction of the static maximum; aileron, elevator, rudder as a
// fraction of their maximum; a step of the differential front tilt (right minus left delta_t) from where the
// servos are, as a fraction of what a servo travels in one time constant (+: the left rotor further forward,
// which yaws the nose right).
inline constexpr int kActuators = 8;
inline constexpr int kDifferentialTilt = 7;
using ActuatorVector = Eigen::Matrix<double, kActuators, 1>;
using Effectiveness = Eigen::Matrix<double, 5, kActuators>;

struct AllocationRequest {
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();
  double force_x_n = 0.0;
  double force_z_n = 0.0;
  // Row weights of the two force rows: 1 controls that axis, 0 leaves it free (the moment rows weigh 1).
  double weight_x = 0.0;
  double weight_z = 1.0;
  std::array<double, 2> tilt_command_rad{1.5707963267948966, 1.5707963267948966};
  double rear_rotor_limit = 1.0;  // upper bound of the rear rotors, 0 = stopped (fixed-wing)
  // Share of differential_tilt_max available (1 in multicopter, 0 in fixed wing where the rudder and the
  // differential thrust take over).
  double differential_tilt_share = 1.0;
  // Front-left and front-right thrust [N] the differential-tilt column is linearised with (the last cycle's);
  // NaN: a quarter of the vertical force demand each.
  std::array<double, 2> front_thrust_n{std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::quiet_NaN()};
  // The last tilt command (left, right), where the state has no measured tilt.
  std::array<double, 2> previous_tilt_rad{std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::quiet_NaN()};
};

struct AllocationResult {
  vehicle::Kp2Inputs inputs{};
  ActuatorVector actuators = ActuatorVector::Zero();
  VirtualControl demanded = VirtualControl::Zero();
  VirtualControl achieved = VirtualControl::Zero();  // B * actuators
  std::array<double, 4> thrust_n{};
  AxisSaturation saturation{};
};

class ControlAllocator {
 public:
  ControlAllocator(const AllocatorParams& p, const propulsion::PropulsionParams& propulsion);

  // Effectiveness at the given tilts (left, right) and dynamic pressure. The differential-tilt column is the
  // derivative of the front rotors' forces and moments at these tilts, for the thrusts `front_thrust_n`
  // (FL, FR) and a differential step of `differential_tilt_rad` per unit.
  Effectiveness effectiveness(const std::array<double, 2>& tilt_rad, double dynamic_pressure_pa,
                              const std::array<double, 2>& front_thrust_n = {0.0, 0.0},
                              double differential_tilt_rad = 0.0) const;
  // Left and right tilt commands for a collective tilt and a differential (left minus right is
  // -differential), shifted together as far as needed to stay inside the tilt stops [0, pi/2] (the difference
  // is what yaws).
  static std::array<double, 2> split_tilt(double collective_rad, double differential_rad);
  AllocationResult allocate(const AllocationRequest& request, const VehicleState& state) const;

  // Throttle that gives `thrust_n` at the axial inflow, density and bus voltage (inverse of the
  // propeller and motor model, bisection on the rotor speed).
  double throttle_for_thrust(double thrust_n, double inflow_mps, double density_kgm3, double bus_v) const;
  double max_static_thrust_n() const { return max_thrust_n_; }
  double reaction_torque_ratio_m() const { return km_; }
  const AllocatorParams& params() const { return p_; }

 private:
  AllocatorParams p_;
  propulsion::PropulsionParams propulsion_;
  propulsion::Propeller propeller_;
  propulsion::Motor motor_;
  double max_thrust_n_;
  double km_;  // shaft torque per thrust at the static reference point
  double tilt_step_rad_;  // tilt servo travel in one time constant (rate limit x time constant)
};

}  // namespace vdt::control
