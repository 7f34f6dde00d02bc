#pragma once
// The KP-2 propulsion system as one block of ODE states for the vehicle integrator: two tilt
// actuators, four motor/rotor speeds and the battery, with the resulting force and moment about
// the CG in body FRD. derivatives() allocates nothing and keeps no state of its own.

#include <Eigen/Core>
#include <array>
#include <span>

#include "vdt/propulsion/battery.hpp"
#include "vdt/propulsion/motor.hpp"
#include "vdt/propulsion/propeller.hpp"
#include "vdt/propulsion/rate_limited_actuator.hpp"
#include "vdt/propulsion/rotor_geometry.hpp"

namespace vdt::propulsion {

struct PropulsionParams {
  std::array<RotorGeometry, 4> rotors = kp2RotorLayout();
  // Two tilt actuators (left, right front rotor): differential tilt is available for yaw in
  // hover; command both alike for a single-actuator pair.
  std::array<RateLimitedActuatorParams, 2> tilt_actuators{kp2TiltActuator(), kp2TiltActuator()};
  PropellerParams propeller{};  // one unit type for all four rotors
  MotorParams motor{};
  BatteryParams battery{};
  double auxiliary_power_w = 10.0;  // flight controller, receivers, servos (estimate)

  void validate() const;  // throws ParameterError
};

struct PropulsionInputs {
  std::array<double, 4> throttle{};                             // normalised [0, 1] per rotor (clamped)
  std::array<double, 2> tilt_command_rad{};                     // delta_t: pi/2 VTOL .. 0 cruise
  Eigen::Vector3d air_velocity_body = Eigen::Vector3d::Zero();  // CG velocity relative to the air, FRD
  Eigen::Vector3d body_rate = Eigen::Vector3d::Zero();          // p, q, r
  double air_density_kgm3 = 1.225;
};

struct RotorOutput {
  double omega_rad_s = 0.0;
  double omega_command_rad_s = 0.0;
  double inflow_mps = 0.0;  // local air speed along the thrust axis into the disc
  double advance_ratio = 0.0;
  double thrust_n = 0.0;
  double torque_nm = 0.0;  // aerodynamic shaft torque
  double motor_current_a = 0.0;
  double input_power_w = 0.0;
  bool over_peak_current = false;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_body = Eigen::Vector3d::Zero();             // about the CG, all terms below
  Eigen::Vector3d reaction_moment_body = Eigen::Vector3d::Zero();    // shaft torque + spin-up
  Eigen::Vector3d gyroscopic_moment_body = Eigen::Vector3d::Zero();  // body rate and tilt rate
};

struct PropulsionOutputs {
  Eigen::Vector3d force_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_body = Eigen::Vector3d::Zero();
  std::array<RotorOutput, 4> rotors{};
  std::array<double, 2> tilt_rad{};
  std::array<double, 2> tilt_rate_rad_s{};
  BatteryOutput battery{};
  double bus_power_w = 0.0;
};

class PropulsionSystem {
 public:
  static constexpr int kRotors = 4;
  static constexpr int kTiltActuators = 2;
  static constexpr int kStates = kTiltActuators + kRotors + Battery::kStates;
  static constexpr int tiltIndex(int actuator) { return actuator; }
  static constexpr int omegaIndex(int rotor) { return kTiltActuators + rotor; }
  static constexpr int kSoc = kTiltActuators + kRotors + Battery::kSoc;
  static constexpr int kRcVoltage = kTiltActuators + kRotors + Battery::kRcVoltage;

  explicit PropulsionSystem(const PropulsionParams& params = PropulsionParams{});

  // xdot and out are fully written. Throws InputError on a non-finite input or density <= 0.
  void derivatives(std::span<const double, kStates> x, const PropulsionInputs& in,
                   std::span<double, kStates> xdot, PropulsionOutputs& out) const;

  // Rotors stopped, both tilts at tilt_rad, battery at rest at soc.
  std::array<double, kStates> initialState(double soc, double tilt_rad) const;

  const PropulsionParams& params() const { return params_; }
  const Propeller& propeller() const { return propeller_; }
  const Motor& motor() const { return motor_; }
  const Battery& battery() const { return battery_; }
  const RateLimitedActuator& tiltActuator(int i) const { return tilt_[static_cast<std::size_t>(i)]; }

 private:
  PropulsionParams params_;
  Propeller propeller_;
  Motor motor_;
  Battery battery_;
  std::array<RateLimitedActuator, 2> tilt_;
};

}  // namespace vdt::propulsion
