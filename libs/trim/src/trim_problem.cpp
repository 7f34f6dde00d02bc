#include "trim_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "vdt/dynamics/atmosphere.hpp"
#include "vdt/dynamics/quaternion.hpp"

namespace vdt::trim::detail {
namespace {

// Least-effort objective (see objective()).
constexpr double kPowerScale = 1000.0;  // W
constexpr double kThrottleWeight = 0.01;
constexpr double kSurfaceWeight = 0.5;
constexpr double kRollWeight = 1.0;
constexpr double kPitchWeight = 0.01;

}  // namespace

TrimProblem::TrimProblem(const vehicle::Kp2Model& model, const TrimRequest& request)
    : model_(model), request_(request), omega_ref_(model.propulsion().propeller().referenceOmega()) {
  const dynamics::AtmosphereState air = dynamics::Atmosphere().at_altitude(request_.altitude_m);
  env_.density_kgm3 = air.density;
  env_.speed_of_sound_mps = air.speed_of_sound;
  using propulsion::kFrontRight, propulsion::kRearLeft;
  if (request_.symmetric) {
    active_ = {con::kAcceleration + 0,    con::kAcceleration + 2,  con::kAcceleration + 4,
               con::kMotor + kFrontRight, con::kMotor + kRearLeft, con::kRc};
  } else {
    for (int i = 0; i < con::kMaxCount; ++i) active_.push_back(i);
  }
}

void TrimProblem::bounds(Decision& lo, Decision& hi) const {
  const TrimBounds& b = request_.bounds;
  lo[var::kPitch] = b.pitch_min_rad;
  hi[var::kPitch] = b.pitch_max_rad;
  lo[var::kRoll] = -b.roll_max_abs_rad;
  hi[var::kRoll] = b.roll_max_abs_rad;
  for (int i = 0; i < 4; ++i) {
    lo[var::kThrottle + i] = b.throttle_min;
    hi[var::kThrottle + i] = b.throttle_max;
    lo[var::kOmega + i] = 0.0;
    hi[var::kOmega + i] = 1.5;
  }
  for (int i = 0; i < 2; ++i) {
    lo[var::kTilt + i] = request_.tilt_rad ? *request_.tilt_rad : b.tilt_min_rad;
    hi[var::kTilt + i] = request_.tilt_rad ? *request_.tilt_rad : b.tilt_max_rad;
  }
  lo[var::kElevator] = -b.elevator_max_abs_rad;
  hi[var::kElevator] = b.elevator_max_abs_rad;
  lo[var::kAileron] = -b.aileron_max_abs_rad;
  hi[var::kAileron] = b.aileron_max_abs_rad;
  lo[var::kRudder] = -b.rudder_max_abs_rad;
  hi[var::kRudder] = b.rudder_max_abs_rad;
  lo[var::kRcVoltage] = -1.0;
  hi[var::kRcVoltage] = 10.0;
  if (request_.symmetric) {
    // Mirrored or zero by symmetry (assemble()): fixed, so Ipopt removes them.
    using propulsion::kFrontLeft, propulsion::kRearRight;
    for (int i :
         {var::kRoll, var::kAileron, var::kRudder, var::kThrottle + kFrontLeft, var::kThrottle + kRearRight,
          var::kOmega + kFrontLeft, var::kOmega + kRearRight, var::kTilt + 1}) {
      lo[i] = hi[i] = 0.0;
    }
  }
}

Decision TrimProblem::initial_guess(double tilt_guess_rad) const {
  Decision z = Decision::Zero();
  const double tilt = request_.tilt_rad ? *request_.tilt_rad : tilt_guess_rad;
  for (int i = 0; i < 4; ++i) {
    z[var::kThrottle + i] = 0.65;
    z[var::kOmega + i] = 0.65;
  }
  z[var::kTilt] = z[var::kTilt + 1] = tilt;
  z[var::kRcVoltage] = 0.3;
  return z;
}

void TrimProblem::assemble(const Decision& zin, FullState& x, vehicle::Kp2Inputs& in) const {
  using namespace vehicle;
  Decision z = zin;
  if (request_.symmetric) {
    using propulsion::kFrontLeft, propulsion::kFrontRight, propulsion::kRearLeft, propulsion::kRearRight;
    z[var::kRoll] = z[var::kAileron] = z[var::kRudder] = 0.0;
    z[var::kThrottle + kFrontLeft] = z[var::kThrottle + kFrontRight];
    z[var::kThrottle + kRearRight] = z[var::kThrottle + kRearLeft];
    z[var::kOmega + kFrontLeft] = z[var::kOmega + kFrontRight];
    z[var::kOmega + kRearRight] = z[var::kOmega + kRearLeft];
    z[var::kTilt + 1] = z[var::kTilt];
  }
  dynamics::RigidBodyState body;
  body.position_ned = Eigen::Vector3d(0.0, 0.0, -request_.altitude_m);
  body.attitude = dynamics::quaternion_from_euler(z[var::kRoll], z[var::kPitch], 0.0);
  const double g = request_.flight_path_rad;
  const Eigen::Vector3d v_ned = request_.airspeed_mps * Eigen::Vector3d(std::cos(g), 0.0, -std::sin(g));
  body.velocity_body = body.attitude.toRotationMatrix().transpose() * v_ned;
  x = model_.make_state(body, request_.state_of_charge, z[var::kTilt]);

  for (int i = 0; i < 4; ++i) in.throttle[static_cast<std::size_t>(i)] = z[var::kThrottle + i];
  for (int i = 0; i < 2; ++i) {
    in.tilt_rad[static_cast<std::size_t>(i)] = z[var::kTilt + i];
    x[layout::tilt(i)] = z[var::kTilt + i];
  }
  in.elevator_rad = z[var::kElevator];
  in.aileron_rad = z[var::kAileron];
  in.rudder_rad = z[var::kRudder];
  for (int i = 0; i < 4; ++i) x[layout::omega(i)] = z[var::kOmega + i] * omega_ref_;
  x[layout::kRcVoltage] = z[var::kRcVoltage];

  // Servos at their (mixed) commands: their derivatives vanish, so they need no constraint.
  const auto& cs = model_.surfaces();
  const auto ail = cs.aileronMixer().mix(in.aileron_rad).surfaces;
  const auto rv = cs.ruddervatorMixer().mix({in.elevator_rad, in.rudder_rad}).surfaces;
  x[layout::surface(propulsion::ControlSurfaceSystem::kAileronLeft)] = ail.left_rad;
  x[layout::surface(propulsion::ControlSurfaceSystem::kAileronRight)] = ail.right_rad;
  x[layout::surface(propulsion::ControlSurfaceSystem::kRuddervatorLeft)] = rv.left_rad;
  x[layout::surface(propulsion::ControlSurfaceSystem::kRuddervatorRight)] = rv.right_rad;
}

void TrimProblem::constraints(const Decision& z, double* g, vehicle::Kp2Outputs& out) const {
  using namespace vehicle;
  FullState x;
  Kp2Inputs in;
  assemble(z, x, in);
  FullState xdot;
  model_.derivative(Kp2Model::ConstState(x.data(), layout::kSize), in, env_,
                    Kp2Model::State(xdot.data(), layout::kSize), out);
  for (int i = 0; i < 3; ++i) {
    g[con::kAcceleration + i] = xdot[layout::kVelocity + i];
    g[con::kAcceleration + 3 + i] = xdot[layout::kRate + i];
  }
  const double tau = model_.propulsion().motor().params().time_constant_s;
  for (int i = 0; i < 4; ++i) g[con::kMotor + i] = xdot[layout::omega(i)] * tau / omega_ref_;
  g[con::kRc] = xdot[layout::kRcVoltage] * model_.propulsion().params().battery.rc_time_constant_s;
}

double TrimProblem::objective(const Decision& z) const {
  // Battery power is the physical effort; the quadratic terms only break ties (pitch against tilt, lateral
  // symmetry, an idle rotor's throttle) and are small next to it.
  std::array<double, con::kMaxCount> g{};
  vehicle::Kp2Outputs out;
  constraints(z, g.data(), out);
  return objective(z, out);
}

double TrimProblem::objective(const Decision& z, const vehicle::Kp2Outputs& out) const {
  double f = out.propulsion.bus_power_w / kPowerScale;
  for (int i = 0; i < 4; ++i) f += kThrottleWeight * z[var::kThrottle + i] * z[var::kThrottle + i];
  // (In a symmetric request the mirrored throttles are fixed at zero: the weight then counts each pair once.)
  f += kSurfaceWeight * (z[var::kElevator] * z[var::kElevator] + z[var::kAileron] * z[var::kAileron] +
                         z[var::kRudder] * z[var::kRudder]);
  f += kRollWeight * z[var::kRoll] * z[var::kRoll] + kPitchWeight * z[var::kPitch] * z[var::kPitch];
  return f;
}

void TrimProblem::objective_gradient(const Decision& z, double* grad) const {
  Decision lo, hi;
  bounds(lo, hi);
  for (int i = 0; i < var::kCount; ++i) {
    const double h = 1e-6 * (1.0 + std::fabs(z[i]));
    Decision a = z, b = z;
    a[i] = std::min(z[i] + h, hi[i]);
    b[i] = std::max(z[i] - h, lo[i]);
    const double d = a[i] - b[i];
    grad[i] = d > 0.0 ? (objective(a) - objective(b)) / d : 0.0;
  }
}

}  // namespace vdt::trim::detail
