#pragma once
// Rotor aerodynamics of one propulsion unit: thrust and shaft torque from rotor speed, axial inflow
// and air density, scaled from the wind-tunnel table by advance-ratio similarity.

#include "vdt/propulsion/thrust_curve.hpp"

namespace vdt::propulsion {

struct PropellerParams {
  double diameter_m = 0.381;  // 15 x 7 in (seed paper); kp2.md's CT/CP map is for a 0.4064 m prop
  // Rotor speed at which the table was measured at full throttle and zero inflow (kp2.md: 67.3 N
  // static ~ 10,600 rpm). Sets CT0 and the advance ratio scale.
  double reference_speed_rpm = 10600.0;
  double reference_density_kgm3 = 1.225;  // table assumed at ISA sea level (not stated in the paper)
  // Advance ratio J = V / (n D) of zero thrust (kp2.md map: CT negative past about J = 0.6).
  double zero_thrust_advance_ratio = 0.6;
  double static_ct_over_cp = 0.0645 / 0.0229;  // kp2.md map at J = 0, kept for the 15 in prop
  // Share of static shaft power that remains at the zero-thrust advance ratio (blade profile drag).
  double profile_power_fraction = 0.3;
  double rotor_inertia_kgm2 = 4.2e-4;  // estimate: ~28 g carbon 15 in blade + 5215 outrunner bell
  ThrustTableParams thrust_table{};

  void validate() const;  // throws ParameterError
};

struct PropellerLoads {
  double thrust_n = 0.0;   // along the rotor's thrust axis
  double torque_nm = 0.0;  // aerodynamic shaft torque opposing rotation (>= 0)
  double advance_ratio = 0.0;
};

class Propeller {
 public:
  explicit Propeller(const PropellerParams& params);

  // omega_rad_s >= 0; inflow_mps is the axial air speed into the disc (positive: flow arriving
  // from ahead of the thrust direction, as in the wind tunnel).
  PropellerLoads loads(double omega_rad_s, double inflow_mps, double density_kgm3) const;

  const PropellerParams& params() const { return params_; }
  const MaxThrustCurve& curve() const { return curve_; }
  double referenceOmega() const { return omega_ref_; }
  double staticThrustCoefficient() const { return ct0_; }  // T = CT rho n^2 D^4, n in rev/s
  double staticPowerCoefficient() const { return cp0_; }   // P = CP rho n^3 D^5
  double referenceTorque() const { return torque_ref_; }   // static, reference speed and density

 private:
  PropellerParams params_;
  MaxThrustCurve curve_;
  double omega_ref_;
  double ct0_;
  double cp0_;
  double torque_ref_;
};

}  // namespace vdt::propulsion
