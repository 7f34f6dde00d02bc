#include "vdt/control/allocator.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "vdt/control/param_table.hpp"

namespace vdt::control {

namespace {

constexpr int kRowX = 3;
constexpr int kRowZ = 4;

// PX4 ControlAllocationSequentialDesaturation::computeDesaturationGain: the shift along d that brings the
// largest violations of both bounds back (sum of the most negative and most positive needed gains). The
// differential tilt step is left out: its bounds move with the servos every cycle, and a shift of the
// collective or the yaw to honour them would trade real moments for a small servo step (it is clipped alone).
double desaturation_gain(const ActuatorVector& u, const ActuatorVector& d, const ActuatorVector& lo,
                         const ActuatorVector& hi) {
  double k_min = 0.0;
  double k_max = 0.0;
  for (int i = 0; i < kActuators; ++i) {
    if (i == kDifferentialTilt) continue;
    if (std::fabs(d[i]) < 1e-9) continue;
    if (u[i] < lo[i]) {
      const double k = (lo[i] - u[i]) / d[i];
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
    }
    if (u[i] > hi[i]) {
      const double k = (hi[i] - u[i]) / d[i];
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
    }
  }
  return k_min + k_max;
}

// Shifts u along d (twice, the second half-step balances upper against lower violations, as PX4), with the
// total gain kept in [k_lo, k_hi]. Returns the gain applied.
double desaturate(ActuatorVector& u, const ActuatorVector& d, const ActuatorVector& lo, const ActuatorVector& hi,
                  double k_lo, double k_hi) {
  double total = 0.0;
  for (double share : {1.0, 0.5}) {
    const double k = std::clamp(total + share * desaturation_gain(u, d, lo, hi), k_lo, k_hi) - total;
    u += k * d;
    total += k;
  }
  return total;
}

// The largest g in [0, 1] with u + g d inside the bounds (the tilt step not counted); 0 if u is outside
// already.
double feasible_fraction(const ActuatorVector& u, const ActuatorVector& d, const ActuatorVector& lo,
                         const ActuatorVector& hi) {
  double g = 1.0;
  for (int i = 0; i < kActuators; ++i) {
    if (i == kDifferentialTilt || std::fabs(d[i]) < 1e-12) continue;
    const double room = d[i] > 0.0 ? hi[i] - u[i] : lo[i] - u[i];
    g = std::min(g, std::max(0.0, room / d[i]));
  }
  return g;
}

}  // namespace

const ParamSet<AllocatorParams>& AllocatorParams::table() {
  using P = AllocatorParams;
  using units::si;
  static const ParamSet<P> set{
      "allocation",
      "Control allocation: surface limits and the control derivatives of the effectiveness matrix.",
      {
          {"aileron_max_deg", &P::aileron_max_rad, units::kDeg, 0.0, 28.0, "aileron deflection used"},
          {"elevator_max_deg", &P::elevator_max_rad, units::kDeg, 0.0, 28.0, "elevator deflection used"},
          {"rudder_max_deg", &P::rudder_max_rad, units::kDeg, 0.0, 28.0,
           "rudder deflection (what the ruddervators have left around the elevator)"},
          {"differential_tilt_max_deg", &P::differential_tilt_max_rad, units::kDeg, 0.0, 28.0,
           "largest left/right front-tilt difference used for yaw; 0 turns it off"},
          {"cl_delta_a", &P::cl_delta_a, si("1/rad"), -5.0, 5.0,
           "roll moment derivative of the aileron (AeroDB)"},
          {"cm_delta_e", &P::cm_delta_e, si("1/rad"), -10.0, 10.0,
           "pitch moment derivative of the elevator (AeroDB)"},
          {"cn_delta_r", &P::cn_delta_r, si("1/rad"), -5.0, 5.0,
           "yaw moment derivative of the rudder (AeroDB)"},
          {"wing_area_m2", &P::wing_area_m2, si("m^2"), 1e-3, 100.0, "reference area"},
          {"span_m", &P::span_m, si("m"), 1e-2, 100.0, "reference span"},
          {"chord_m", &P::chord_m, si("m"), 1e-3, 10.0, "reference chord"},
      }};
  return set;
}

void AllocatorParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

ControlAllocator::ControlAllocator(const AllocatorParams& p, const propulsion::PropulsionParams& propulsion)
    : p_(p),
      propulsion_(propulsion),
      propeller_(propulsion.propeller),
      motor_(propulsion.motor, propeller_.referenceOmega()),
      max_thrust_n_(
          propeller_.loads(propeller_.referenceOmega(), 0.0, propulsion.propeller.reference_density_kgm3)
              .thrust_n),
      km_(propeller_.referenceTorque() / max_thrust_n_),
      tilt_step_rad_(propulsion.tilt_actuators[0].rate_limit_rad_s *
                     propulsion.tilt_actuators[0].time_constant_s) {
  p_.validate();
  propulsion_.validate();
}

std::array<double, 2> ControlAllocator::split_tilt(double collective, double differential) {
  constexpr double kStop = 1.5707963267948966;
  const double half = 0.5 * std::clamp(differential, -kStop, kStop);
  double left = collective - half;
  double right = collective + half;
  // The difference yaws, the common part is the transition's: near a stop both move away from it together.
  const double over = std::max(left, right) - kStop;
  if (over > 0.0) {
    left -= over;
    right -= over;
  }
  const double under = -std::min(left, right);
  if (under > 0.0) {
    left += under;
    right += under;
  }
  return {left, right};
}

Effectiveness ControlAllocator::effectiveness(const std::array<double, 2>& tilt, double qbar,
                                              const std::array<double, 2>& front_thrust_n,
                                              double differential_tilt_rad) const {
  Effectiveness b = Effectiveness::Zero();
  for (int i = 0; i < 4; ++i) {
    const auto& g = propulsion_.rotors[static_cast<std::size_t>(i)];
    const double t = g.tilt_actuator >= 0 ? tilt[static_cast<std::size_t>(g.tilt_actuator)] : 1.5707963267948966;
    const Eigen::Vector3d a = g.axis(t);
    const double sigma = propulsion::spinSign(g.spin);
    // Moment of unit thrust: lever arm plus the shaft reaction (against the rotor's angular velocity).
    b.block<3, 1>(0, i) = max_thrust_n_ * (g.position_m.cross(a) - sigma * km_ * a);
    b(kRowX, i) = max_thrust_n_ * a.x();
    b(kRowZ, i) = max_thrust_n_ * a.z();
    if (g.tilt_actuator < 0) continue;
    // Differential tilt, linearised: left delta_t = collective - d/2, right + d/2 (d > 0 turns the left
    // thrust forward and the right one up: nose right). Column = T * d(r x a - sigma k_M a; a)/d(delta_t) *
    // (-+ d/2).
    const double thrust = front_thrust_n[g.tilt_actuator == propulsion::kTiltLeft ? 0 : 1];
    const double side = g.tilt_actuator == propulsion::kTiltLeft ? -0.5 : 0.5;
    const Eigen::Vector3d da = g.axisRate(t, 1.0);
    b.block<3, 1>(0, kDifferentialTilt) +=
        side * differential_tilt_rad * thrust * (g.position_m.cross(da) - sigma * km_ * da);
    b(kRowX, kDifferentialTilt) += side * differential_tilt_rad * thrust * da.x();
    b(kRowZ, kDifferentialTilt) += side * differential_tilt_rad * thrust * da.z();
  }
  const double q = std::max(0.0, qbar) * p_.wing_area_m2;
  b(0, 4) = q * p_.span_m * p_.cl_delta_a * p_.aileron_max_rad;
  b(1, 5) = q * p_.chord_m * p_.cm_delta_e * p_.elevator_max_rad;
  b(2, 6) = q * p_.span_m * p_.cn_delta_r * p_.rudder_max_rad;
  return b;
}

double ControlAllocator::throttle_for_thrust(double thrust_n, double inflow, double rho, double bus_v) const {
  if (!(thrust_n > 0.0)) return 0.0;
  const double omega_max = 1.6 * propeller_.referenceOmega();
  double lo = 0.0;
  double hi = omega_max;
  if (propeller_.loads(hi, inflow, rho).thrust_n < thrust_n) {
    lo = hi;
  } else {
    for (int k = 0; k < 20; ++k) {  // 1.8e3 rad/s / 2^20: far below a rotor's speed resolution
      const double mid = 0.5 * (lo + hi);
      (propeller_.loads(mid, inflow, rho).thrust_n < thrust_n ? lo : hi) = mid;
    }
  }
  const double omega = 0.5 * (lo + hi);
  return std::clamp(omega / (motor_.speedConstant() * bus_v), 0.0, 1.0);
}

AllocationResult ControlAllocator::allocate(const AllocationRequest& r, const VehicleState& s) const {
  AllocationResult out;
  const double diff_max = std::clamp(r.differential_tilt_share, 0.0, 1.0) * p_.differential_tilt_max_rad;
  // The rotor columns sit at the tilts the rotors have (measured; else the last command; else this one).
  std::array<double, 2> tilt = r.tilt_command_rad;
  for (std::size_t k = 0; k < 2; ++k) {
    if (std::isfinite(s.tilt_rad[k])) {
      tilt[k] = s.tilt_rad[k];
    } else if (std::isfinite(r.previous_tilt_rad[k])) {
      tilt[k] = r.previous_tilt_rad[k];
    }
  }
  // The differential tilt is allocated as a step from where the servos are, no larger than they travel in one
  // time constant: the yaw the allocator counts on is then what the rotors give now plus what the servos can
  // add soon. An absolute command behind a 15 deg/s servo is a moment that arrives late and reverses late
  // (a hover yaw step overshot 55 deg that way). A sustained yaw walks the tilt out step by step and the
  // differential thrust hands the moment over to it.
  const double present_diff = tilt[1] - tilt[0];
  const double step = diff_max > 0.0 ? std::min(diff_max, tilt_step_rad_) : 0.0;
  const Eigen::Vector3d v_air = s.air_velocity();
  const double rho = s.air_density_kgm3 > 0.0 ? s.air_density_kgm3 : 1.225;
  const double qbar = 0.5 * rho * v_air.squaredNorm();
  std::array<double, 2> front = r.front_thrust_n;
  for (double& f : front) {
    if (!std::isfinite(f)) f = 0.25 * std::max(0.0, -r.force_z_n);
    f = std::max(0.0, f);
  }
  Effectiveness b = effectiveness(tilt, qbar, front, step);
  if (r.rear_rotor_limit <= 1e-6) {
    // Stopped rotors are not actuators: left in, the pseudo-inverse would lean on them and lose the moment.
    b.col(propulsion::kRearLeft).setZero();
    b.col(propulsion::kRearRight).setZero();
  }

  out.demanded << r.torque_nm, r.force_x_n, r.force_z_n;
  Eigen::Matrix<double, 5, 1> w;
  w << 1.0, 1.0, 1.0, std::clamp(r.weight_x, 0.0, 1.0), std::clamp(r.weight_z, 0.0, 1.0);
  Effectiveness wb = w.asDiagonal() * b;
  // The differential tilt is no part of the least-norm solve: it steps in where the rotors' yaw runs out and
  // hands the moment back when they have room (below). In the solve it would share every yaw transient, and a
  // 15 deg/s servo reverses too late for that.
  wb.col(kDifferentialTilt).setZero();
  Eigen::JacobiSVD<Eigen::Matrix<double, 5, kActuators>> svd(wb, Eigen::ComputeFullU | Eigen::ComputeFullV);
  svd.setThreshold(1e-3);
  const Eigen::Matrix<double, kActuators, 5> pinv =
      svd.solve(Eigen::Matrix<double, 5, 5>::Identity()) * w.asDiagonal().toDenseMatrix();

  const double bus_v = std::isfinite(s.battery_voltage_v) && s.battery_voltage_v > 1.0
                           ? s.battery_voltage_v
                           : propulsion_.motor.reference_voltage_v;
  // What full throttle gives at this voltage and density (static): the rotors' upper bound.
  const double v_ratio = bus_v / propulsion_.motor.reference_voltage_v;
  const double upper = std::min(1.0, v_ratio * v_ratio * rho / propulsion_.propeller.reference_density_kgm3);
  ActuatorVector lo, hi;
  double step_lo = 0.0, step_hi = 0.0;
  if (step > 0.0) {
    step_lo = std::clamp((-diff_max - present_diff) / step, -1.0, 1.0);
    step_hi = std::clamp((diff_max - present_diff) / step, -1.0, 1.0);
  }
  lo << 0.0, 0.0, 0.0, 0.0, -1.0, -1.0, -1.0, step_lo;
  hi << upper, upper, upper, upper, 1.0, 1.0, 1.0, step_hi;
  const double rear = std::clamp(r.rear_rotor_limit, 0.0, 1.0) * upper;
  hi[propulsion::kRearLeft] = rear;
  hi[propulsion::kRearRight] = rear;

  // Sequential desaturation, priorities: roll/pitch, then vertical force, then forward force, then yaw.
  VirtualControl no_yaw = out.demanded;
  no_yaw[2] = 0.0;
  ActuatorVector u = pinv * no_yaw;
  const ActuatorVector d_z = pinv.col(kRowZ);
  const ActuatorVector d_x = pinv.col(kRowX);
  const ActuatorVector d_yaw = pinv.col(2);
  // Yaw left free in this first solve (the least-norm one over every yaw): with the front rotors tilted apart
  // the collective itself yaws, and a solve for zero yaw would unbalance the rotors to cancel it.
  u -= (d_yaw.dot(u) / std::max(d_yaw.squaredNorm(), 1e-12)) * d_yaw;
  constexpr double kFree = 1e9;
  desaturate(u, d_z, lo, hi, -kFree, kFree);
  const double fx = r.force_x_n;
  desaturate(u, d_x, lo, hi, fx > 0.0 ? -fx : 0.0, fx > 0.0 ? 0.0 : -fx);  // only reduce |Fx|
  desaturate(u, d_z, lo, hi, -kFree, kFree);
  // The yaw still missing (the demand less what the rest already yaws), reduced if need be, never reversed.
  const double mz = r.torque_nm.z() - b.row(2).dot(u);
  u += mz * d_yaw;
  desaturate(u, d_yaw, lo, hi, mz > 0.0 ? -mz : 0.0, mz > 0.0 ? 0.0 : -mz);
  // What the rotors could not give of the yaw, the tilt servos make up as far as their next step goes; when
  // the rotors have yaw to spare the tilt steps back toward zero and they take its moment over.
  const double b_tilt_yaw = b(2, kDifferentialTilt);
  if (std::fabs(b_tilt_yaw) > 1e-9) {
    const double missing = r.torque_nm.z() - b.row(2).dot(u);
    const double tol = 1e-3 + 1e-3 * std::fabs(r.torque_nm.z());
    double du = 0.0;
    if (std::fabs(missing) > tol) {
      du = std::clamp(missing / b_tilt_yaw, lo[kDifferentialTilt], hi[kDifferentialTilt]);
    } else if (std::fabs(present_diff) > 1e-9) {
      du = std::clamp(-present_diff / step, lo[kDifferentialTilt], hi[kDifferentialTilt]);
      const ActuatorVector take_over = (-du * b_tilt_yaw) * d_yaw;
      const double g = feasible_fraction(u, take_over, lo, hi);
      du *= g;
      u += g * take_over;
    }
    u[kDifferentialTilt] = du;
    // Its small roll and pitch side effects are taken out again (those axes come first).
    const Eigen::Vector3d side = du * b.block<3, 1>(0, kDifferentialTilt);
    u -= side.x() * pinv.col(0) + side.y() * pinv.col(1);
  }
  desaturate(u, d_z, lo, hi, -kFree, kFree);
  u = u.cwiseMax(lo).cwiseMin(hi);
  out.actuators = u;
  out.achieved = b * u;
  for (int k = 0; k < 3; ++k) {
    const double e = out.demanded[k] - out.achieved[k];
    const double tol = 1e-3 + 1e-3 * std::fabs(out.demanded[k]);
    out.saturation.positive[static_cast<std::size_t>(k)] = e > tol;
    out.saturation.negative[static_cast<std::size_t>(k)] = e < -tol;
  }

  for (int i = 0; i < 4; ++i) {
    const auto& g = propulsion_.rotors[static_cast<std::size_t>(i)];
    const double t = g.tilt_actuator >= 0 ? tilt[static_cast<std::size_t>(g.tilt_actuator)] : 1.5707963267948966;
    const Eigen::Vector3d a = g.axis(t);
    const double inflow = (v_air + s.body_rate.cross(g.position_m)).dot(a);
    const double thrust = u[i] * max_thrust_n_;
    out.thrust_n[static_cast<std::size_t>(i)] = thrust;
    out.inputs.throttle[static_cast<std::size_t>(i)] = throttle_for_thrust(thrust, inflow, rho, bus_v);
  }
  const double collective = 0.5 * (r.tilt_command_rad[0] + r.tilt_command_rad[1]);
  out.inputs.tilt_rad =
      step > 0.0 ? split_tilt(collective,
                              std::clamp(present_diff + u[kDifferentialTilt] * step, -diff_max, diff_max))
                 : r.tilt_command_rad;
  out.inputs.aileron_rad = u[4] * p_.aileron_max_rad;
  out.inputs.elevator_rad = u[5] * p_.elevator_max_rad;
  out.inputs.rudder_rad = u[6] * p_.rudder_max_rad;
  return out;
}

}  // namespace vdt::control
