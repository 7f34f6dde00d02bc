#include "vdt/control/flight_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "vdt/control/control_math.hpp"
#include "vdt/control/errors.hpp"
#include "vdt/dynamics/quaternion.hpp"
#include "vdt/propulsion/edge_units.hpp"

namespace vdt::control {

namespace {
constexpr double kG = 9.80665;
constexpr double kHalfPi = std::numbers::pi / 2;
}  // namespace

std::string_view name(FlightMode m) noexcept {
  switch (m) {
    case FlightMode::kHold: return "hold";
    case FlightMode::kTakeoff: return "takeoff";
    case FlightMode::kLand: return "land";
    case FlightMode::kVelocity: return "velocity";
    case FlightMode::kPosition: return "position";
    case FlightMode::kWaypoints: return "waypoints";
    case FlightMode::kOffboard: return "offboard";
  }
  return "?";
}

FlightController::FlightController(const ControlGains& gains, const propulsion::PropulsionParams& propulsion)
    : gains_(gains),
      position_(gains.mc.position),
      slew_(gains.mc.position),
      velocity_(gains.mc.velocity),
      thrust_(gains.mc.thrust),
      attitude_(gains.mc.attitude),
      mc_rate_(gains.mc.rate, "multicopter.rate"),
      tecs_(gains.fw.tecs),
      l1_(gains.fw.l1),
      navigator_(gains.fw.navigation, gains.fw.tecs, gains.fw.l1),
      brake_(gains.vtol),
      fw_attitude_(gains.fw.attitude),
      fw_rate_(gains.fw.rate, "fixed_wing.rate"),
      vtol_(gains.vtol),
      allocator_(gains.allocation, propulsion),
      land_(gains.modes.land_detector),
      total_max_thrust_n_(4.0 * allocator_.max_static_thrust_n()) {
  gains_.validate();
}

bool FlightController::arm() {
  if (!land_.landed()) return false;
  if (!status_.armed) {
    status_.armed = true;
    home_pending_ = true;
    reset_controllers();
    set_mode(FlightMode::kHold);
  }
  return true;
}

void FlightController::disarm() {
  status_.armed = false;
  reset_controllers();
}

void FlightController::start_airborne() {
  status_.armed = true;
  home_pending_ = true;
  land_ = LandDetector(gains_.modes.land_detector);
  airborne_pending_ = true;
  reset_controllers();
  set_mode(FlightMode::kHold);
}

void FlightController::set_mode(FlightMode m) {
  status_.mode = m;
  capture_pending_ = true;
  fw_entry_pending_ = true;
  fw_entry_altitude_ = kNaN;
  hold_brake_ = false;
}

void FlightController::hold() { set_mode(FlightMode::kHold); }

void FlightController::takeoff(double altitude_m) {
  if (!std::isfinite(altitude_m) || altitude_m <= 0.0) {
    throw CommandError("takeoff", "altitude must be a positive number of metres");
  }
  if (vtol_.state() != VtolState::kMultirotor) {
    throw CommandError("takeoff",
                       std::string("refused in ") + std::string(name(vtol_.state())) +
                           ": the vehicle is flying on its wing; climb with set_velocity or go_to");
  }
  takeoff_altitude_ = altitude_m;
  set_mode(FlightMode::kTakeoff);
}

void FlightController::land() {
  set_mode(FlightMode::kLand);
  fw_request_pending_ = false;
  // PX4 VTOL land: a fixed-wing vehicle transitions back first and lands as a multicopter where that ends.
  if (vtol_.state() == VtolState::kFixedWing || vtol_.state() == VtolState::kTransitionToFw)
    mc_request_pending_ = true;
}

void FlightController::set_velocity(const VelocityCommand& c) {
  if (!c.velocity_ned.allFinite() || !std::isfinite(c.yaw_rate_rad_s)) {
    throw CommandError("velocity", "velocity and yaw rate must be finite");
  }
  velocity_cmd_ = c;
  if (status_.mode != FlightMode::kVelocity) set_mode(FlightMode::kVelocity);
}

void FlightController::go_to(const PositionCommand& c) {
  if (!c.position_ned.allFinite()) throw CommandError("position", "position must be finite");
  position_cmd_ = c;
  set_mode(FlightMode::kPosition);
}

void FlightController::follow_waypoints(const WaypointCommand& c) {
  if (c.waypoints_ned.empty()) throw CommandError("waypoints", "at least one waypoint is needed");
  for (const auto& w : c.waypoints_ned) {
    if (!w.allFinite()) throw CommandError("waypoints", "waypoints must be finite");
  }
  waypoints_ = c;
  status_.waypoint_index = 0;
  set_mode(FlightMode::kWaypoints);
}

void FlightController::set_offboard(const OffboardSetpoint& s) {
  if (!s.has_position() && !s.has_velocity() && !s.has_acceleration()) {
    throw CommandError("offboard", "setpoint holds no position, velocity or acceleration");
  }
  offboard_ = s;
  if (status_.mode != FlightMode::kOffboard) set_mode(FlightMode::kOffboard);
}

bool FlightController::transition_to_fw() {
  if (!status_.armed || land_.landed()) return false;
  if (status_.mode == FlightMode::kTakeoff || status_.mode == FlightMode::kLand)
    return false;  // PX4 denies both
  if (vtol_.state() != VtolState::kMultirotor) return vtol_.state() != VtolState::kTransitionToMc;
  fw_request_pending_ = true;
  return true;
}

bool FlightController::transition_to_mc() {
  fw_request_pending_ = false;  // a front transition asked for but not yet begun is called off
  if (vtol_.state() == VtolState::kMultirotor) return true;
  mc_request_pending_ = true;
  return true;
}

void FlightController::reset_controllers() {
  slew_.reset();
  velocity_.reset();
  mc_rate_.reset();
  fw_rate_.reset();
  tecs_.reset();
  saturation_ = AxisSaturation{};
}

vehicle::Kp2Inputs FlightController::idle_output() {
  vehicle::Kp2Inputs in;
  in.tilt_rad = {kHalfPi, kHalfPi};
  status_.collective = 0.0;
  status_.torque_nm.setZero();
  status_.allocation = AllocationResult{};
  status_.allocation.inputs = in;
  return in;
}

void FlightController::update_yaw(double yaw_cmd, double yaw_rate_cmd, double dt) {
  const double rate_max = gains_.modes.yaw_rate_max;
  if (std::isfinite(yaw_cmd)) {
    // A heading is approached at no more than the yaw-rate limit (PX4 MPC_YAWRAUTO_MAX), with that rate as
    // feed-forward: a step straight into the attitude loop asks for 200 deg/s, which the differential tilt
    // (a 15 deg/s servo) would have to reverse late (a 90 deg step peaked at 134 deg that way, 97 slewed).
    const double error = wrap_pi(yaw_cmd - yaw_sp_);
    const double step = std::clamp(error, -rate_max * dt, rate_max * dt);
    yaw_sp_ = wrap_pi(yaw_sp_ + step);
    yaw_rate_ff_ = std::fabs(error) > rate_max * dt ? step / dt : 0.0;
  } else {
    yaw_rate_ff_ = std::isfinite(yaw_rate_cmd) ? std::clamp(yaw_rate_cmd, -rate_max, rate_max) : 0.0;
    yaw_sp_ = wrap_pi(yaw_sp_ + yaw_rate_ff_ * dt);
  }
}

FlightController::McSetpoint FlightController::mode_setpoint(const VehicleState& s, double dt) {
  McSetpoint sp;
  if (capture_pending_) {
    hold_position_ = s.position_ned;
    capture_pending_ = false;
  }
  const auto& m = gains_.modes;
  switch (status_.mode) {
    case FlightMode::kHold:
      // After a back transition the vehicle still moves at the exit speed: it stops first and holds where it
      // stopped (PX4 brakes before the position lock) instead of flying back to where the transition ended.
      if (hold_brake_ && s.velocity_ned.head<2>().norm() < m.hold_lock_speed_mps) {
        hold_position_.head<2>() = s.position_ned.head<2>();
        hold_brake_ = false;
      }
      sp.position = hold_position_;
      if (hold_brake_) {
        sp.position.head<2>().setConstant(kNaN);
        sp.velocity = Eigen::Vector3d(0.0, 0.0, kNaN);
      }
      update_yaw(kNaN, 0.0, dt);
      break;
    case FlightMode::kTakeoff: {
      sp.position = Eigen::Vector3d(hold_position_.x(), hold_position_.y(), home_.z() - takeoff_altitude_);
      sp.z_up_limit = m.takeoff_speed_mps;
      update_yaw(kNaN, 0.0, dt);
      // PX4 AUTO.TAKEOFF ends in Hold at the take-off point: from there a transition (denied in Takeoff) or any
      // other mode may follow.
      if (std::fabs(s.position_ned.z() - sp.position.z()) < m.takeoff_done_m && std::fabs(s.velocity_ned.z()) < 0.3) {
        set_mode(FlightMode::kHold);
        hold_position_ = sp.position;
        capture_pending_ = false;
      }
      break;
    }
    case FlightMode::kLand:
      sp.position = Eigen::Vector3d(hold_position_.x(), hold_position_.y(), kNaN);
      sp.velocity = Eigen::Vector3d(kNaN, kNaN, m.land_speed_mps);
      update_yaw(kNaN, 0.0, dt);
      break;
    case FlightMode::kVelocity:
      sp.velocity = velocity_cmd_.velocity_ned;
      update_yaw(velocity_cmd_.yaw_rad, velocity_cmd_.yaw_rate_rad_s, dt);
      break;
    case FlightMode::kPosition:
      sp.position = position_cmd_.position_ned;
      sp.xy_speed_limit = std::isfinite(position_cmd_.speed_mps) ? position_cmd_.speed_mps : m.default_speed_mps;
      update_yaw(position_cmd_.yaw_rad, 0.0, dt);
      break;
    case FlightMode::kWaypoints: {
      auto& i = status_.waypoint_index;
      const auto& w = waypoints_.waypoints_ned;
      while (i + 1 < w.size() && (w[i] - s.position_ned).norm() < m.waypoint_acceptance_m) ++i;
      sp.position = w[i];
      sp.xy_speed_limit = std::isfinite(waypoints_.speed_mps) ? waypoints_.speed_mps : m.default_speed_mps;
      update_yaw(kNaN, 0.0, dt);
      break;
    }
    case FlightMode::kOffboard:
      sp.position = offboard_.position_ned;
      sp.velocity = offboard_.velocity_ned;
      sp.acceleration = offboard_.acceleration_ned;
      update_yaw(offboard_.yaw_rad, offboard_.yaw_rate_rad_s, dt);
      break;
  }
  return sp;
}

double FlightController::wing_lift_body_z(const VehicleState& s) const {
  const Eigen::Vector3d v = s.air_velocity();
  const double speed = v.norm();
  const auto& l = gains_.lift;
  if (speed < l.min_airspeed_mps) return 0.0;
  const double alpha = std::atan2(v.z(), v.x());
  double cl = std::clamp(l.cl0 + l.cl_alpha * alpha, -l.cl_max, l.cl_max);
  // Past 20 deg the estimate fades out: the linear model says nothing about deep stall.
  const double fade = std::clamp((0.7 - std::fabs(alpha)) / 0.35, 0.0, 1.0);
  cl *= fade;
  const double lift = 0.5 * s.air_density_kgm3 * speed * speed * gains_.allocation.wing_area_m2 * cl;
  return -lift * std::cos(alpha);  // lift acts along -z of the wind axes
}

double FlightController::turn_pitch_offset(const VehicleState& s, double roll) const {
  // A banked wing must lift 1 / cos(roll) times the weight: the extra angle of attack up front, so that TECS
  // does not first have to lose altitude to find it (PX4 does the same through the TECS load factor).
  const double qs =
      0.5 * s.air_density_kgm3 * s.air_velocity().squaredNorm() * gains_.allocation.wing_area_m2;
  if (qs < 1.0 || !(gains_.lift.cl_alpha > 0.0)) return 0.0;
  const double load_factor = 1.0 / std::max(0.5, std::cos(roll));
  return (load_factor - 1.0) * gains_.fw.tecs.mass_kg * kG / (qs * gains_.lift.cl_alpha);
}

double FlightController::ground_course(const VehicleState& s) const {
  return s.velocity_ned.head<2>().norm() > 3.0 ? std::atan2(s.velocity_ned.y(), s.velocity_ned.x()) : s.yaw();
}

FwSetpoint FlightController::fw_mode_setpoint(const VehicleState& s, double dt) {
  if (fw_entry_pending_) {
    navigator_.enter(s, ground_course(s), fw_entry_altitude_);
    fw_entry_pending_ = false;
    fw_entry_altitude_ = kNaN;
  }
  switch (status_.mode) {
    case FlightMode::kHold:
    case FlightMode::kTakeoff:  // refused in FW; a takeoff still running when FW is reached holds
      return navigator_.hold();
    case FlightMode::kLand:  // the back transition is on its way (land())
      return navigator_.locked_line();
    case FlightMode::kVelocity:
      return navigator_.velocity(velocity_cmd_.velocity_ned, velocity_cmd_.yaw_rate_rad_s, s, dt);
    case FlightMode::kPosition:
      return navigator_.fly_to(position_cmd_.position_ned, position_cmd_.speed_mps, s);
    case FlightMode::kWaypoints:
      return navigator_.waypoints(waypoints_.waypoints_ned, status_.waypoint_index, waypoints_.speed_mps, s);
    case FlightMode::kOffboard:
      if (std::isfinite(offboard_.position_ned.x()) && std::isfinite(offboard_.position_ned.y())) {
        return navigator_.fly_to(offboard_.position_ned, kNaN, s);
      }
      // Velocity only (acceleration-only setpoints have no fixed-wing meaning: course and altitude are kept).
      return navigator_.velocity(offboard_.velocity_ned, offboard_.yaw_rate_rad_s, s, dt);
  }
  return navigator_.hold();
}

vehicle::Kp2Inputs FlightController::update(const VehicleState& s, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw CommandError("update", "dt must be positive");
  if (!s.position_ned.allFinite() || !s.velocity_ned.allFinite() || !s.body_rate.allFinite() ||
      !s.attitude.coeffs().allFinite()) {
    throw CommandError("update", "vehicle state is not finite");
  }
  const double t = s.time_s;
  const double height = -s.position_ned.z();
  status_.vtol_state = vtol_.state();
  if (!status_.armed) {
    land_.set_landed(height);
    status_.landed = true;
    capture_pending_ = true;
    return idle_output();
  }
  if (airborne_pending_) {
    land_.set_landed(height - 2.0 * gains_.modes.land_detector.takeoff_height_m);
    land_.update(t, 0.0, 0.0, 1.0, false, height);  // leaves "landed" at once
    airborne_pending_ = false;
  }
  if (home_pending_) {
    home_ = s.position_ned;
    home_pending_ = false;
  }
  if (!yaw_captured_ || capture_pending_) {
    if (!yaw_captured_) yaw_sp_ = s.yaw();
    yaw_captured_ = true;
  }

  // Air data: speed and its filtered rate (TECS needs dV/dt).
  const double airspeed = s.airspeed();
  if (std::isfinite(last_airspeed_)) {
    airspeed_rate_ += lowpass_alpha(dt, 2.0) * ((airspeed - last_airspeed_) / dt - airspeed_rate_);
  }
  last_airspeed_ = airspeed;
  const double ground_speed = s.velocity_ned.head<2>().norm();

  // Horizontal acceleration for the back-transition brake: the state's, else the filtered velocity
  // difference.
  if (s.acceleration_ned.allFinite()) {
    acceleration_ne_ = s.acceleration_ned.head<2>();
  } else if (last_velocity_ne_.allFinite()) {
    acceleration_ne_ +=
        lowpass_alpha(dt, 2.0) * ((s.velocity_ned.head<2>() - last_velocity_ne_) / dt - acceleration_ne_);
  }
  last_velocity_ne_ = s.velocity_ned.head<2>();

  if (fw_request_pending_) {
    fw_request_pending_ = false;
    if (vtol_.request_fixed_wing(t)) {
      navigator_.enter(s, ground_course(s));  // the front transition flies straight on at this altitude
      fw_entry_pending_ = true;               // and the mode takes over once in fixed wing
      tecs_.reset();
    }
  }
  if (mc_request_pending_) {
    mc_request_pending_ = false;
    if (vtol_.state() != VtolState::kMultirotor && vtol_.state() != VtolState::kTransitionToMc) {
      navigator_.enter(s, ground_course(s));  // brake along the present track, hold this altitude
    }
    vtol_.request_multirotor(t);
    velocity_.reset();
  }
  const double measured_tilt = std::isfinite(s.tilt_rad[0]) && std::isfinite(s.tilt_rad[1])
                                   ? propulsion::tiltToPx4(0.5 * (s.tilt_rad[0] + s.tilt_rad[1]))
                                   : kNaN;
  const VtolSchedule sched = vtol_.update(t, airspeed, ground_speed, measured_tilt);
  const VtolState vs = vtol_.state();
  status_.vtol_state = vs;
  status_.mc_weight = sched.mc_weight;
  status_.tilt_px4 = sched.tilt_px4;
  if (vs == VtolState::kMultirotor && last_vtol_ != VtolState::kMultirotor) {
    // A finished back transition lands or flies on to its targets as a multicopter; velocity (a fixed-wing
    // course and airspeed) and hold become a hold where it ends.
    const FlightMode m = status_.mode;
    const bool keep = m == FlightMode::kLand || m == FlightMode::kPosition || m == FlightMode::kWaypoints ||
                      m == FlightMode::kOffboard;
    set_mode(keep ? m : FlightMode::kHold);
    hold_brake_ = !keep;
    yaw_sp_ = s.yaw();
    fw_rate_.reset();
    velocity_.reset();  // charged by a braking it did not steer
    status_.back_transition_end = vtol_.back_transition_end();
    status_.back_transition_s = vtol_.back_transition_duration_s();
  }
  if (vs == VtolState::kTransitionToMc && last_vtol_ != VtolState::kTransitionToMc) brake_.reset();
  if (vs == VtolState::kFixedWing && last_vtol_ != VtolState::kFixedWing) {
    // The mode takes over at the altitude the transition held, not at what phase 2 happened to leave.
    fw_entry_pending_ = true;
    fw_entry_altitude_ = navigator_.locked_line().altitude_m;
  }
  last_vtol_ = vs;

  const bool fw_active = vs != VtolState::kMultirotor;
  // In transitions and fixed wing the multicopter mode setpoint is not flown (only the altitude, below).
  McSetpoint sp = fw_active ? McSetpoint{} : mode_setpoint(s, dt);
  FwSetpoint fw_sp;
  if (vs == VtolState::kFixedWing) {
    fw_sp = fw_mode_setpoint(s, dt);
  } else if (fw_active) {
    fw_sp = navigator_.locked_line();
  }
  status_.fw_setpoint = fw_sp;
  if (!fw_active) status_.cross_track_m = 0.0;
  // Landed: spool only when the setpoint leads up (PX4 offboard / takeoff rule).
  if (land_.landed()) {
    const bool up = (std::isfinite(sp.position.z()) && sp.position.z() < s.position_ned.z() - 0.2) ||
                    (std::isfinite(sp.velocity.z()) && sp.velocity.z() < -0.1) ||
                    (std::isfinite(sp.acceleration.z()) && sp.acceleration.z() < -0.1);
    if (!up || vs != VtolState::kMultirotor) {
      reset_controllers();
      yaw_sp_ = s.yaw();
      status_.landed = true;
      land_.update(t, s.velocity_ned.z(), ground_speed, 0.0, false, height);
      return idle_output();
    }
  }

  // Multicopter part: position/velocity/thrust (the vertical channel runs in every state but FW).
  Eigen::Vector3d mc_pos_sp = sp.position;
  Eigen::Vector3d mc_vel_ff = sp.velocity;
  if (fw_active) {
    // Transitions: only the altitude is held by the multicopter loops; the horizontal path is the line.
    mc_pos_sp = Eigen::Vector3d(kNaN, kNaN, -fw_sp.altitude_m);
    mc_vel_ff = Eigen::Vector3d(kNaN, kNaN, 0.0);
  }
  Eigen::Vector3d vel_sp = position_.update(mc_pos_sp, mc_vel_ff, s.position_ned, sp.xy_speed_limit);
  if (std::isfinite(sp.z_up_limit) && std::isfinite(vel_sp.z())) vel_sp.z() = std::max(vel_sp.z(), -sp.z_up_limit);
  if (vs == VtolState::kTransitionToMc) {
    // Brake along the current course: the velocity setpoint falls at VT_B_DEC_MSS from the present speed.
    const Eigen::Vector2d v = s.velocity_ned.head<2>();
    const double speed = v.norm();
    // P on this offset asks for exactly VT_B_DEC_MSS.
    const double target = std::max(0.0, speed - gains_.vtol.b_dec_mss / std::max(0.1, gains_.mc.velocity.xy_p));
    vel_sp.head<2>() = speed > 1e-3 ? Eigen::Vector2d(v * (target / speed)) : Eigen::Vector2d::Zero();
  }
  Eigen::Vector3d acc_ff = sp.acceleration;
  if (vs == VtolState::kMultirotor) {
    vel_sp = slew_.update(vel_sp, s.velocity_ned, dt, acc_ff);
  } else {
    slew_.reset();
  }
  const Eigen::Vector3d acc_sp = velocity_.acceleration(vel_sp, acc_ff, s.velocity_ned, s.acceleration_ned, dt);
  const ThrustSetpoint thr = thrust_.thrust(acc_sp);
  velocity_.integrate(thr, dt);
  status_.position_sp = mc_pos_sp;
  status_.velocity_sp = vel_sp;
  status_.acceleration_sp = acc_sp;
  status_.collective = thr.collective;

  // Attitude setpoint: multicopter from the thrust vector; in transitions and FW from L1 + TECS.
  Eigen::Quaterniond q_sp = ThrustControl::attitude(thr.thrust_ned, yaw_sp_);
  double fw_thrust_n = 0.0;
  double roll_sp = 0.0, pitch_sp = 0.0;
  if (fw_active) {
    const Eigen::Vector2d pos = s.position_ned.head<2>();
    const Eigen::Vector2d vel = s.velocity_ned.head<2>();
    const L1Output l1 = fw_sp.kind == FwPathKind::kLoiter
                            ? l1_.loiter(fw_sp.point, fw_sp.radius_m, fw_sp.direction, pos, vel)
                            : l1_.follow_line(fw_sp.point, fw_sp.course_rad, pos, vel);
    status_.cross_track_m = l1.cross_track_m;
    const bool tecs_active = vs == VtolState::kFixedWing || vtol_.in_phase2();
    const TecsOutput te =
        tecs_.update(fw_sp.altitude_m, fw_sp.airspeed_mps, height, -s.velocity_ned.z(), airspeed,
                     airspeed_rate_, dt, vs == VtolState::kFixedWing ? -1.0 : 0.0, fw_sp.climb_rate_mps);
    if (!tecs_active) tecs_.reset();
    fw_thrust_n = te.thrust_n * sched.fw_thrust_scale;
    roll_sp = l1.roll_rad;
    if (vs == VtolState::kTransitionToMc) {
      // PX4 back transition: pitch up as far as the deceleration needs (brake), roll from the multicopter's
      // lateral correction blended with the line's; the rotors hold the altitude.
      const Eigen::Vector3d e = dynamics::euler_from_quaternion(q_sp);
      pitch_sp = brake_.update(vel, acceleration_ne_, dt);
      roll_sp = sched.mc_weight * e.x() + (1.0 - sched.mc_weight) * l1.roll_rad;
    } else {
      pitch_sp = sched.pitch_sp + sched.tecs_pitch_share * te.pitch_rad;
      if (vs == VtolState::kFixedWing) pitch_sp += turn_pitch_offset(s, roll_sp);
    }
    yaw_sp_ = s.yaw();
    q_sp = dynamics::quaternion_from_euler(roll_sp, pitch_sp,
                                           vs == VtolState::kTransitionToMc ? fw_sp.course_rad : s.yaw());
  }
  status_.attitude_sp = q_sp;

  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  if (sched.mc_weight > 0.0) {
    const Eigen::Vector3d rate_sp = attitude_.update(s.attitude, q_sp, fw_active ? 0.0 : yaw_rate_ff_);
    status_.rate_sp = rate_sp;
    torque += sched.mc_weight * mc_rate_.torque_nm(mc_rate_.update(rate_sp, s.body_rate, dt, saturation_));
  } else {
    mc_rate_.reset();
  }
  if (sched.mc_weight < 1.0) {
    const Eigen::Vector3d e = dynamics::euler_from_quaternion(q_sp);
    const Eigen::Vector3d rate_sp = fw_attitude_.update(s.attitude, e.x(), e.y(), airspeed);
    if (sched.mc_weight <= 0.0) status_.rate_sp = rate_sp;
    torque += (1.0 - sched.mc_weight) * fw_rate_.torque_nm(fw_rate_.update(rate_sp, s.body_rate, dt, saturation_));
  } else {
    fw_rate_.reset();
  }
  status_.torque_nm = torque;

  // Rotor vertical force: the collective along body z, less what the wing already carries.
  const Eigen::Vector3d body_z = s.attitude * Eigen::Vector3d::UnitZ();
  const double up_needed_n = -thr.thrust_ned.z() * total_max_thrust_n_;  // vertical component in NED
  double fz = fw_active ? -up_needed_n / std::max(0.3, body_z.z()) : -thr.collective * total_max_thrust_n_;
  fz = std::min(0.0, fz - wing_lift_body_z(s));

  AllocationRequest req;
  req.torque_nm = torque;
  req.force_x_n = fw_thrust_n;
  req.force_z_n = fz;
  req.weight_x = sched.weight_x;
  req.weight_z = sched.weight_z;
  const double tilt = propulsion::tiltFromPx4(sched.tilt_px4);
  req.tilt_command_rad = {tilt, tilt};
  req.rear_rotor_limit = sched.rear_limit;
  req.differential_tilt_share = sched.differential_tilt_share;
  req.front_thrust_n = {status_.allocation.thrust_n[propulsion::kFrontLeft],
                        status_.allocation.thrust_n[propulsion::kFrontRight]};
  req.previous_tilt_rad = status_.allocation.inputs.tilt_rad;
  status_.allocation = allocator_.allocate(req, s);
  saturation_ = status_.allocation.saturation;

  // Touchdown: trying to descend, not moving, thrust low.
  const bool descending = std::isfinite(vel_sp.z()) && vel_sp.z() > 0.3;
  land_.update(t, s.velocity_ned.z(), ground_speed, thr.collective / gains_.mc.thrust.hover_thrust, descending,
               height);
  status_.landed = land_.landed();
  if (land_.landed() && status_.mode == FlightMode::kLand) {
    disarm();
    return idle_output();
  }
  return status_.allocation.inputs;
}

}  // namespace vdt::control
