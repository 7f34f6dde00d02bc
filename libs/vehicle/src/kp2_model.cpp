#include "vdt/vehicle/kp2_model.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "vdt/aero/body_loads.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/vehicle/errors.hpp"

namespace vdt::vehicle {
namespace {

const Kp2Parameters& validated(const Kp2Parameters& p) {
  p.validate();
  return p;
}

// Rotor hubs are given relative to the design CG; the propulsion library wants them about the actual CG.
propulsion::PropulsionParams shifted_propulsion(const Kp2Parameters& p) {
  propulsion::PropulsionParams out = p.propulsion;
  for (auto& rotor : out.rotors) rotor.position_m -= p.cg_offset_m;
  return out;
}

dynamics::GroundContactOptions gear_contact(const Kp2Parameters& p) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(p.gear.points_m.size());
  for (const auto& point : p.gear.points_m) points.push_back(point - p.cg_offset_m);
  return dynamics::uniform_skid_contact(std::move(points), p.mass_kg, p.gear.static_deflection_m,
                                        p.gear.mu_static, p.gear.mu_kinetic);
}

const std::shared_ptr<const aero::AeroDb>& non_null(const std::shared_ptr<const aero::AeroDb>& db) {
  if (!db) throw VehicleParameterError("aerodb", "null", "the vehicle model needs an aerodynamic database");
  return db;
}

}  // namespace

Kp2Model::Kp2Model(const Kp2Parameters& params, std::shared_ptr<const aero::AeroDb> aerodb)
    : params_(validated(params)),
      aerodb_(non_null(aerodb)),
      body_(dynamics::MassProperties(params_.mass_kg, params_.inertia)),
      propulsion_(shifted_propulsion(params_)),
      surfaces_(params_.surfaces),
      contact_(gear_contact(params_)),
      aero_reference_from_cg_(aerodb_->reference().moment_reference_point_m - params_.cg_offset_m) {
  for (const auto& p : contact_.options().points_body) gear_radius_ = std::max(gear_radius_, p.norm());
}

void Kp2Model::derivative(ConstState x, const Kp2Inputs& in, const Environment& env, State xdot,
                          Kp2Outputs& out) const {
  const double* q = x.data() + layout::kQuaternion;
  // Built once and shared by the air data, the gear and the rigid body.
  const Eigen::Matrix3d r_bn = dynamics::body_to_ned(q);
  const Eigen::Vector3d v_body(x[layout::kVelocity], x[layout::kVelocity + 1], x[layout::kVelocity + 2]);
  const Eigen::Vector3d omega(x[layout::kRate], x[layout::kRate + 1], x[layout::kRate + 2]);
  const double density = env.density_at(x[2]);
  const double speed_of_sound = env.speed_of_sound_at(x[2]);

  // Air-relative kinematics at the CG; the AeroDB's rate derivatives take care of the offset of its reference
  // point.
  out.air_velocity_body = v_body - r_bn.transpose() * env.wind_ned_mps;
  const Eigen::Vector3d omega_air = omega - env.wind_rate_body;

  // Servos first: the AeroDB consumes the equivalent deflections of the actual surface positions.
  const propulsion::SurfaceCommand surface_cmd{in.aileron_rad, in.elevator_rad, in.rudder_rad};
  surfaces_.derivatives(std::span<const double, propulsion::ControlSurfaceSystem::kStates>(
                            x.data() + layout::kSurfaces, propulsion::ControlSurfaceSystem::kStates),
                        surface_cmd,
                        std::span<double, propulsion::ControlSurfaceSystem::kStates>(
                            xdot.data() + layout::kSurfaces, propulsion::ControlSurfaceSystem::kStates),
                        out.surfaces);

  const aero::AeroDb& db = *aerodb_;
  const aero::AirData air = aero::air_data(out.air_velocity_body);
  out.airspeed_mps = air.airspeed_mps;
  out.alpha_rad = air.alpha_rad;
  out.beta_rad = air.beta_rad;
  out.mach = air.airspeed_mps / speed_of_sound;
  out.dynamic_pressure_pa = 0.5 * density * air.airspeed_mps * air.airspeed_mps;
  const aero::NondimensionalRates rates =
      aero::nondimensional_rates(omega_air, air.airspeed_mps, db.reference());
  const auto& eq = out.surfaces.equivalent;
  aero::Coefficients c =
      db.evaluate(aero::make_query(air, out.mach, rates, eq.elevator_rad, eq.aileron_rad, eq.rudder_rad));
  const AeroScales& s = params_.aero_scale;
  c.CL *= s.lift;
  c.CD *= s.drag;
  c.CY *= s.side_force;
  c.Cl *= s.roll;
  c.Cm *= s.pitch;
  c.Cn *= s.yaw;
  out.coefficients = c;
  out.aero_flags = c.flags;
  // The wind axes from the air velocity directly: no sin/cos of the angles just computed from it.
  const aero::BodyLoads at_reference =
      aero::body_loads(c, aero::wind_to_body(out.air_velocity_body), out.dynamic_pressure_pa, db.reference());
  out.aero_force_body = at_reference.force_N;
  // M_cg = M_ref + r_ref x F with r_ref the reference point relative to the actual CG.
  out.aero_moment_body = at_reference.moment_Nm + aero_reference_from_cg_.cross(at_reference.force_N);

  propulsion::PropulsionInputs prop_in;
  prop_in.throttle = in.throttle;
  prop_in.tilt_command_rad = in.tilt_rad;
  prop_in.air_velocity_body = out.air_velocity_body;
  prop_in.body_rate = omega;
  prop_in.air_density_kgm3 = density;
  propulsion_.derivatives(std::span<const double, propulsion::PropulsionSystem::kStates>(
                              x.data() + layout::kPropulsion, propulsion::PropulsionSystem::kStates),
                          prop_in,
                          std::span<double, propulsion::PropulsionSystem::kStates>(
                              xdot.data() + layout::kPropulsion, propulsion::PropulsionSystem::kStates),
                          out.propulsion);
  out.propulsion_force_body = out.propulsion.force_body;
  out.propulsion_moment_body = out.propulsion.moment_body;

  const std::span<const double> body_state(x.data(), dynamics::rb::kSize);
  // Exact shortcut: no gear point can touch while the CG is higher above the ground than the farthest point.
  if (contact_.options().ground_z_ned - x[2] > gear_radius_) {
    out.contact = dynamics::ContactLoads{};
  } else {
    out.contact = contact_.loads(body_state, r_bn);
  }

  out.total_force_body = out.aero_force_body + out.propulsion_force_body + out.contact.force_body;
  out.total_moment_body = out.aero_moment_body + out.propulsion_moment_body + out.contact.moment_body;
  body_.derivative(body_state, out.total_force_body, out.total_moment_body,
                   std::span<double>(xdot.data(), dynamics::rb::kSize), r_bn);
  out.linear_acceleration_body =
      Eigen::Vector3d(xdot[layout::kVelocity], xdot[layout::kVelocity + 1], xdot[layout::kVelocity + 2]);
  out.angular_acceleration_body =
      Eigen::Vector3d(xdot[layout::kRate], xdot[layout::kRate + 1], xdot[layout::kRate + 2]);
}

Eigen::Matrix<double, Kp2Model::kStateSize, 1> Kp2Model::make_state(const dynamics::RigidBodyState& body,
                                                                    double soc, double tilt_rad) const {
  Eigen::Matrix<double, kStateSize, 1> x = Eigen::Matrix<double, kStateSize, 1>::Zero();
  body.pack(std::span<double>(x.data(), dynamics::rb::kSize));
  const auto prop = propulsion_.initialState(soc, tilt_rad);
  for (int i = 0; i < propulsion::PropulsionSystem::kStates; ++i) x[layout::kPropulsion + i] = prop[i];
  return x;
}

dynamics::RigidBodyState Kp2Model::resting_on_ground(double ground_z_ned) const {
  double lowest = -1e300;
  for (const auto& p : contact_.options().points_body) lowest = std::max(lowest, p.z());
  dynamics::RigidBodyState s;
  s.position_ned = Eigen::Vector3d(0.0, 0.0, ground_z_ned - lowest + params_.gear.static_deflection_m);
  return s;
}

void Kp2Model::set_aerodb(std::shared_ptr<const aero::AeroDb> aerodb) {
  aerodb_ = non_null(std::move(aerodb));
  aero_reference_from_cg_ = aerodb_->reference().moment_reference_point_m - params_.cg_offset_m;
}

}  // namespace vdt::vehicle
