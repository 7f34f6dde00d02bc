#include "vdt/propulsion/propulsion_system.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "validation.hpp"

namespace vdt::propulsion {
namespace {

const PropulsionParams& checked(const PropulsionParams& p) {
  p.validate();
  return p;
}

void requireFiniteInput(const char* name, double v) {
  if (!std::isfinite(v)) throw InputError(name, v, "must be finite");
}

void checkInputs(const PropulsionInputs& in) {
  // One sum is finite exactly when every term is (NaN and infinities propagate), short of overflow near
  // 1e308; only then are the named checks below needed to say which input is bad.
  double sum = in.air_density_kgm3;
  for (double u : in.throttle) sum += u;
  for (double t : in.tilt_command_rad) sum += t;
  for (int i = 0; i < 3; ++i) sum += in.air_velocity_body[i] + in.body_rate[i];
  if (std::isfinite(sum) && in.air_density_kgm3 > 0.0) return;
  for (double u : in.throttle) requireFiniteInput("throttle", u);
  for (double t : in.tilt_command_rad) requireFiniteInput("tilt_command_rad", t);
  for (int i = 0; i < 3; ++i) {
    requireFiniteInput("air_velocity_body", in.air_velocity_body[i]);
    requireFiniteInput("body_rate", in.body_rate[i]);
  }
  if (!(in.air_density_kgm3 > 0.0) || !std::isfinite(in.air_density_kgm3)) {
    throw InputError("air_density_kgm3", in.air_density_kgm3, "must be finite and > 0");
  }
}

}  // namespace

void PropulsionParams::validate() const {
  for (std::size_t i = 0; i < rotors.size(); ++i) {
    rotors[i].validate(detail::indexed("rotors", i), static_cast<int>(tilt_actuators.size()));
  }
  for (std::size_t i = 0; i < tilt_actuators.size(); ++i) {
    tilt_actuators[i].validate(detail::indexed("tilt_actuators", i));
  }
  propeller.validate();
  motor.validate();
  battery.validate();
  detail::requireNonNegative("auxiliary_power_w", auxiliary_power_w);
}

PropulsionSystem::PropulsionSystem(const PropulsionParams& params)
    : params_(checked(params)),
      propeller_(params_.propeller),
      motor_(params_.motor, propeller_.referenceOmega()),
      battery_(params_.battery),
      tilt_{RateLimitedActuator(params_.tilt_actuators[0], "tilt_actuators[0]"),
            RateLimitedActuator(params_.tilt_actuators[1], "tilt_actuators[1]")} {}

std::array<double, PropulsionSystem::kStates> PropulsionSystem::initialState(double soc, double tilt) const {
  std::array<double, kStates> x{};
  for (int j = 0; j < kTiltActuators; ++j) x[static_cast<std::size_t>(tiltIndex(j))] = tilt;
  x[kSoc] = soc;
  return x;
}

void PropulsionSystem::derivatives(std::span<const double, kStates> x, const PropulsionInputs& in,
                                   std::span<double, kStates> xdot, PropulsionOutputs& out) const {
  checkInputs(in);
  const double j_rotor = params_.propeller.rotor_inertia_kgm2;

  // Rotor axes and their rates need cos and sin of each tilt: computed once per actuator, not per use.
  std::array<double, kTiltActuators> cos_tilt{}, sin_tilt{};
  for (int j = 0; j < kTiltActuators; ++j) {
    const auto k = static_cast<std::size_t>(j);
    cos_tilt[k] = std::cos(x[k]);
    sin_tilt[k] = std::sin(x[k]);
    out.tilt_rad[k] = x[k];
    out.tilt_rate_rad_s[k] = tilt_[k].derivative(x[k], in.tilt_command_rad[k]);
    xdot[k] = out.tilt_rate_rad_s[k];
  }

  // Rotor loads depend on the speed states only, so the bus power is known before the voltage.
  out.bus_power_w = params_.auxiliary_power_w;
  for (int i = 0; i < kRotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RotorGeometry& g = params_.rotors[k];
    RotorOutput& r = out.rotors[k];
    r.omega_rad_s = std::max(x[static_cast<std::size_t>(omegaIndex(i))], 0.0);
    if (g.tilt_actuator >= 0) {
      const auto a = static_cast<std::size_t>(g.tilt_actuator);
      r.axis = cos_tilt[a] * g.axis_cruise + sin_tilt[a] * g.axis_vtol;  // RotorGeometry::axis, trig reused
    } else {
      r.axis = g.axis_vtol;
    }
    const Eigen::Vector3d local_velocity = in.air_velocity_body + in.body_rate.cross(g.position_m);
    r.inflow_mps = local_velocity.dot(r.axis);
    const PropellerLoads loads = propeller_.loads(r.omega_rad_s, r.inflow_mps, in.air_density_kgm3);
    r.thrust_n = loads.thrust_n;
    r.torque_nm = loads.torque_nm;
    r.advance_ratio = loads.advance_ratio;
    const MotorElectrical e = motor_.electrical(r.omega_rad_s, r.torque_nm);
    r.motor_current_a = e.motor_current_a;
    r.input_power_w = e.input_power_w;
    r.over_peak_current = e.motor_current_a > params_.motor.peak_current_a;
    out.bus_power_w += e.input_power_w;
  }

  const std::span<const double, Battery::kStates> xb(x.data() + kSoc, Battery::kStates);
  out.battery = battery_.output(xb, out.bus_power_w);
  battery_.derivatives(xb, out.battery.current_a,
                       std::span<double, Battery::kStates>(xdot.data() + kSoc, Battery::kStates));

  out.force_body.setZero();
  out.moment_body.setZero();
  for (int i = 0; i < kRotors; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const RotorGeometry& g = params_.rotors[k];
    RotorOutput& r = out.rotors[k];
    const std::size_t w = static_cast<std::size_t>(omegaIndex(i));
    r.omega_command_rad_s = motor_.speedCommand(in.throttle[k], out.battery.terminal_v);
    const double omega_dot = motor_.speedDerivative(x[w], r.omega_command_rad_s);
    xdot[w] = omega_dot;

    const double sigma = spinSign(g.spin);
    Eigen::Vector3d axis_rate = Eigen::Vector3d::Zero();  // RotorGeometry::axisRate, trig reused
    if (g.tilt_actuator >= 0) {
      const auto a = static_cast<std::size_t>(g.tilt_actuator);
      axis_rate = out.tilt_rate_rad_s[a] * (-sin_tilt[a] * g.axis_cruise + cos_tilt[a] * g.axis_vtol);
    }
    const Eigen::Vector3d angular_momentum = j_rotor * sigma * r.omega_rad_s * r.axis;
    // The motor applies (Q + J omega_dot) along the spin vector to the rotor; the airframe gets
    // the opposite. The rest of -dh/dt (inertial) is the gyroscopic part.
    r.reaction_moment_body = -sigma * (r.torque_nm + j_rotor * omega_dot) * r.axis;
    r.gyroscopic_moment_body =
        -j_rotor * sigma * r.omega_rad_s * axis_rate - in.body_rate.cross(angular_momentum);
    r.force_body = r.thrust_n * r.axis;
    r.moment_body = g.position_m.cross(r.force_body) + r.reaction_moment_body + r.gyroscopic_moment_body;
    out.force_body += r.force_body;
    out.moment_body += r.moment_body;
  }
}

}  // namespace vdt::propulsion
