#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <numbers>
#include <span>

#include "vdt/aero/aerodb.hpp"
#include "vdt/aero/schema.hpp"
#include "vdt/dynamics/ground_contact.hpp"
#include "vdt/dynamics/rigid_body.hpp"
#include "vdt/propulsion/control_surfaces.hpp"
#include "vdt/propulsion/propulsion_system.hpp"
#include "vdt/vehicle/parameters.hpp"
#include "vdt/vehicle/state_layout.hpp"

namespace vdt::vehicle {

// Pilot / flight-controller commands, held constant over a frame.
struct Kp2Inputs {
  std::array<double, 4> throttle{};  // [0, 1] per rotor, propulsion::RotorIndex order (PX4 quad-X)
  // delta_t per front rotor (left, right): pi/2 thrust up .. 0 thrust forward.
  std::array<double, 2> tilt_rad{std::numbers::pi / 2, std::numbers::pi / 2};
  double aileron_rad = 0.0;  // equivalent deflections (docs/PROPULSION.md sign conventions)
  double elevator_rad = 0.0;
  double rudder_rad = 0.0;
};

// The air the vehicle flies in, held constant over a frame (the Simulator refreshes it each frame).
struct Environment {
  double density_kgm3 = 1.225;
  double speed_of_sound_mps = 340.294;
  Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();  // velocity of the air mass
  Eigen::Vector3d wind_rate_body =
      Eigen::Vector3d::Zero();  // turbulence angular rates (Dryden p_g, q_g, r_g)
  // Optional first-order atmosphere about reference_z_ned: the derivative uses
  // density + density_gradient (z - reference_z) and likewise the speed of sound, so the air stays continuous
  // in altitude within and across frames (the Simulator refreshes the expansion only every metre or so).
  // Zero gradients (the default) mean the values above hold as they are.
  double reference_z_ned = 0.0;
  double density_gradient_kgm4 = 0.0;        // d density / d z_NED [kg/m^3 per m]
  double speed_of_sound_gradient_1ps = 0.0;  // d a / d z_NED [m/s per m]
  // Density and speed of sound at NED height z under the expansion above.
  double density_at(double z_ned) const {
    return density_kgm3 + density_gradient_kgm4 * (z_ned - reference_z_ned);
  }
  double speed_of_sound_at(double z_ned) const {
    return speed_of_sound_mps + speed_of_sound_gradient_1ps * (z_ned - reference_z_ned);
  }
};

// Everything the derivative computes on the way, for telemetry and tests. Loads are body FRD about the CG.
struct Kp2Outputs {
  Eigen::Vector3d air_velocity_body = Eigen::Vector3d::Zero();  // CG velocity relative to the air
  double airspeed_mps = 0.0;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double mach = 0.0;
  double dynamic_pressure_pa = 0.0;
  aero::Coefficients coefficients{};  // after the scale factors
  aero::QueryFlags aero_flags{};      // AeroDB out-of-range (clamped) or non-finite inputs
  Eigen::Vector3d aero_force_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d aero_moment_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d propulsion_force_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d propulsion_moment_body = Eigen::Vector3d::Zero();
  dynamics::ContactLoads contact{};
  Eigen::Vector3d total_force_body = Eigen::Vector3d::Zero();  // excluding gravity
  Eigen::Vector3d total_moment_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration_body = Eigen::Vector3d::Zero();   // u_dot, v_dot, w_dot
  Eigen::Vector3d angular_acceleration_body = Eigen::Vector3d::Zero();  // p_dot, q_dot, r_dot
  propulsion::PropulsionOutputs propulsion{};  // per-rotor thrust, speed, current; battery; tilt
  propulsion::SurfaceOutputs surfaces{};
};

// The assembled KP-2: rigid body + propulsion + control surfaces + aerodynamics + ground contact in one
// allocation-free derivative over the layout:: state vector.
class Kp2Model {
 public:
  static constexpr int kStateSize = layout::kSize;
  using ConstState = std::span<const double, kStateSize>;
  using State = std::span<double, kStateSize>;

  // Throws VehicleParameterError (or the sub-library's typed error) on bad parameters; `aerodb` must not be
  // null.
  Kp2Model(const Kp2Parameters& params, std::shared_ptr<const aero::AeroDb> aerodb);

  // Writes every element of xdot and out. No allocation. Throws propulsion::InputError on non-finite
  // commands.
  void derivative(ConstState x, const Kp2Inputs& in, const Environment& env, State xdot,
                  Kp2Outputs& out) const;

  // A full state: the rigid body as given, rotors stopped, tilts at tilt_rad, surfaces neutral, battery at
  // rest.
  Eigen::Matrix<double, kStateSize, 1> make_state(const dynamics::RigidBodyState& body, double soc,
                                                  double tilt_rad) const;
  // The rigid body resting on its gear at the static deflection, level, at the given NED ground height.
  dynamics::RigidBodyState resting_on_ground(double ground_z_ned = 0.0) const;

  const Kp2Parameters& params() const { return params_; }
  const dynamics::RigidBody& rigid_body() const { return body_; }
  const propulsion::PropulsionSystem& propulsion() const { return propulsion_; }
  const propulsion::ControlSurfaceSystem& surfaces() const { return surfaces_; }
  const aero::AeroDb& aerodb() const { return *aerodb_; }
  const std::shared_ptr<const aero::AeroDb>& aerodb_ptr() const { return aerodb_; }
  // Flies on another database from the next derivative evaluation on (a live swap); not null.
  void set_aerodb(std::shared_ptr<const aero::AeroDb> aerodb);
  // Anchors are discrete states: the Simulator updates them between integrator calls.
  dynamics::GroundContact& contact() { return contact_; }
  const dynamics::GroundContact& contact() const { return contact_; }
  // Moment reference point of the AeroDB relative to the actual CG (body FRD).
  const Eigen::Vector3d& aero_reference_from_cg() const { return aero_reference_from_cg_; }

 private:
  Kp2Parameters params_;
  std::shared_ptr<const aero::AeroDb> aerodb_;
  dynamics::RigidBody body_;
  propulsion::PropulsionSystem propulsion_;
  propulsion::ControlSurfaceSystem surfaces_;
  dynamics::GroundContact contact_;
  Eigen::Vector3d aero_reference_from_cg_;
  double gear_radius_ = 0.0;  // farthest gear point from the CG
};

}  // namespace vdt::vehicle
