#include "vdt/px4sim/commander.hpp"

#include <cmath>

#include "vdt/mavlink/px4_commands.hpp"
#include "vdt/px4sim/errors.hpp"

namespace vdt::px4sim {

using mavlink::MavCmd;
using mavlink::MavResult;
using mavlink::MavSeverity;

namespace {
constexpr double kTakeoffAcceptance = 0.5;  // m below the takeoff altitude counts as reached
constexpr double kReturnAcceptance = 1.0;   // m horizontally from home before descending

NavState loss_target(OffboardLossAction a) {
  switch (a) {
    case OffboardLossAction::kHold: return NavState::kLoiter;
    case OffboardLossAction::kLand: return NavState::kLand;
    case OffboardLossAction::kReturn: return NavState::kReturn;
  }
  return NavState::kLoiter;
}
}  // namespace

Commander::Commander(const Px4Params& params, Autopilot& autopilot) : p_(params), autopilot_(autopilot) {
  p_.validate();
}

void Commander::status(MavSeverity sev, std::string text) { status_.push_back({sev, std::move(text)}); }

std::vector<StatusMessage> Commander::take_status() {
  std::vector<StatusMessage> out;
  out.swap(status_);
  return out;
}

Announcements Commander::take_announcements() {
  Announcements a;
  a.status.swap(status_);
  a.reached.swap(reached_);
  return a;
}

bool Commander::set_params(const Px4Params& p) {
  try {
    p.validate();
  } catch (const Px4ParameterError&) {
    return false;
  }
  p_ = p;
  autopilot_.set_land_speed(p_.land_speed_mps);
  return true;
}

bool Commander::stream_active(double now_s) const {
  const double gap = 1.0 / p_.offboard_min_rate_hz;
  return now_s - last_setpoint_s_ <= gap && last_setpoint_s_ - previous_setpoint_s_ <= gap;
}

mavlink::MavLandedState Commander::landed_state() const {
  using mavlink::MavLandedState;
  if (autopilot_.landed()) return MavLandedState::on_ground;
  if (nav_ == NavState::kTakeoff) return MavLandedState::takeoff;
  if (nav_ == NavState::kLand || (nav_ == NavState::kReturn && return_phase_ == ReturnPhase::kLand) ||
      (nav_ == NavState::kMission && mission_phase_ == MissionPhase::kLand)) {
    return MavLandedState::landing;
  }
  return MavLandedState::in_air;
}

control::OffboardSetpoint Commander::active_target() const {
  if (nav_ == NavState::kOffboard && offboard_) return *offboard_;
  return autopilot_.target();
}

std::uint16_t Commander::active_type_mask() const {
  if (nav_ == NavState::kOffboard && offboard_) return offboard_mask_;
  namespace tm = mavlink::typemask;
  const control::OffboardSetpoint t = autopilot_.target();
  std::uint16_t mask = tm::acceleration_ignore | tm::yaw_rate_ignore;
  if (!t.has_position()) mask |= tm::position_ignore;
  if (!t.has_velocity()) mask |= tm::velocity_ignore;
  return mask;
}

MavResult Commander::handle_command(const mavlink::CommandLong& c, double now_s) {
  switch (c.command) {
    case MavCmd::component_arm_disarm: return arm_disarm(c, now_s);
    case MavCmd::do_set_mode: return set_mode(c, now_s);
    case MavCmd::nav_takeoff: {
      // param7 is AMSL; NaN or not above home: MIS_TAKEOFF_ALT.
      const double rel = std::isfinite(c.param7) ? double{c.param7} - p_.home_alt_m : 0.0;
      takeoff_altitude_m_ = rel > 0.0 ? rel : p_.takeoff_altitude_m;
      set_nav(NavState::kTakeoff, now_s);
      return MavResult::accepted;
    }
    case MavCmd::nav_land: set_nav(NavState::kLand, now_s); return MavResult::accepted;
    case MavCmd::nav_return_to_launch: set_nav(NavState::kReturn, now_s); return MavResult::accepted;
    case MavCmd::do_vtol_transition: return vtol_transition(c);
    case MavCmd::mission_start: {
      const float first = c.param1;
      if (mission_.empty()) {
        status(MavSeverity::critical, "Mission start denied: no mission");
        return MavResult::temporarily_rejected;
      }
      if (first != std::floor(first) || first < 0.0F || first >= static_cast<float>(mission_.size())) {
        return MavResult::denied;
      }
      mission_seq_ = static_cast<std::uint16_t>(first);
      mission_started_ = false;
      failsafe_ = false;
      set_nav(NavState::kMission, now_s);
      return MavResult::accepted;
    }
    default: return MavResult::unsupported;
  }
}

MavResult Commander::arm_disarm(const mavlink::CommandLong& c, double now_s) {
  const bool forced = c.param2 == mavlink::kArmDisarmForce;
  if (c.param1 == 1.0F) return arm(forced, now_s) ? MavResult::accepted : MavResult::temporarily_rejected;
  if (c.param1 == 0.0F) {
    if (!armed_) return MavResult::accepted;
    if (!forced && !autopilot_.landed()) {
      status(MavSeverity::critical, "Disarming denied: not landed");
      return MavResult::temporarily_rejected;
    }
    disarm(forced ? "Disarmed by external command (forced)" : "Disarmed by external command");
    return MavResult::accepted;
  }
  status(MavSeverity::critical, "Unsupported ARM_DISARM param: " + std::to_string(c.param1));
  return MavResult::denied;
}

bool Commander::arm(bool forced, double now_s) {
  if (armed_) return true;
  if (!forced) {
    if (nav_ == NavState::kOffboard && !stream_active(now_s)) {
      status(MavSeverity::critical, "Arming denied: no offboard signal");
      return false;
    }
    if (nav_ == NavState::kLand || nav_ == NavState::kReturn) {
      status(MavSeverity::critical, "Arming denied: not in an arming mode");
      return false;
    }
  }
  if (!autopilot_.arm()) {
    status(MavSeverity::critical, "Arming denied: not landed");
    return false;
  }
  armed_ = true;
  flown_since_arming_ = false;
  landed_since_s_ = now_s;
  failsafe_ = false;
  if (have_state_) home_ = state_.position_ned;
  apply_nav();  // the controller comes up holding; give it the current mode's task
  status(MavSeverity::info, "Armed by external command");
  return true;
}

void Commander::disarm(const std::string& why) {
  autopilot_.disarm();
  armed_ = false;
  status(MavSeverity::info, why);
}

MavResult Commander::set_mode(const mavlink::CommandLong& c, double now_s) {
  const auto mode = mavlink::px4_mode_from_command(c);
  if (!mode) return MavResult::denied;
  const auto target = nav_state_from(*mode);
  if (!target) {
    status(MavSeverity::critical, "Switching to this mode is currently not possible");
    return MavResult::temporarily_rejected;
  }
  if (*target == NavState::kOffboard && !stream_active(now_s)) {
    status(MavSeverity::critical, "Switching to Offboard is currently not possible: no offboard signal");
    return MavResult::temporarily_rejected;
  }
  if (*target == NavState::kMission && mission_.empty()) {
    status(MavSeverity::critical, "Switching to Mission is currently not possible: no mission");
    return MavResult::temporarily_rejected;
  }
  if (*target == NavState::kTakeoff) takeoff_altitude_m_ = p_.takeoff_altitude_m;
  failsafe_ = false;  // the operator took over
  set_nav(*target, now_s);
  return MavResult::accepted;
}

MavResult Commander::vtol_transition(const mavlink::CommandLong& c) {
  const auto want = static_cast<mavlink::MavVtolState>(static_cast<int>(c.param1));
  if (c.param1 != std::floor(c.param1)) return MavResult::denied;
  if (want == mavlink::MavVtolState::fw) {
    if (nav_ == NavState::kTakeoff || nav_ == NavState::kLand || nav_ == NavState::kReturn) {
      status(MavSeverity::critical, "Transition denied in " + std::string(name(nav_)));
      return MavResult::denied;
    }
    if (!armed_ || autopilot_.landed()) {
      status(MavSeverity::critical, "Transition denied: not in air");
      return MavResult::temporarily_rejected;
    }
    return autopilot_.transition_to_fw() ? MavResult::accepted : MavResult::temporarily_rejected;
  }
  if (want == mavlink::MavVtolState::mc) {
    autopilot_.transition_to_mc();
    return MavResult::accepted;
  }
  return MavResult::denied;
}

SetpointReject Commander::on_setpoint(const mavlink::SetPositionTargetLocalNed& m, double now_s) {
  const double yaw = have_state_ ? state_.yaw() : 0.0;
  const DecodedSetpoint d = decode_setpoint(m, yaw);
  if (!d.setpoint) return d.reject;
  previous_setpoint_s_ = last_setpoint_s_;
  last_setpoint_s_ = now_s;  // PX4 stamps with its own clock, never time_boot_ms
  offboard_ = limit_speed(*d.setpoint, p_);
  offboard_mask_ = m.type_mask;
  if (nav_ == NavState::kOffboard && armed_) apply_nav();
  return SetpointReject::kNone;
}

void Commander::set_nav(NavState s, double /*now_s*/) {
  const bool changed = s != nav_;
  nav_ = s;
  if (s == NavState::kReturn) return_phase_ = ReturnPhase::kClimb;
  if (changed) status(MavSeverity::info, "Mode: " + std::string(name(s)));
  if (armed_) apply_nav();
}

void Commander::apply_nav() {
  switch (nav_) {
    case NavState::kPosctl:
    case NavState::kLoiter: autopilot_.hold(); break;
    case NavState::kOffboard:
      // On the ground only a setpoint that leads up spools the rotors (PX4's offboard takeoff rule).
      if (offboard_ && (!autopilot_.landed() || points_up(*offboard_, state_.position_ned.z()))) {
        autopilot_.set_offboard(*offboard_);
      } else {
        autopilot_.hold();
      }
      break;
    case NavState::kLand: autopilot_.land(); break;
    case NavState::kTakeoff:
      autopilot_.takeoff(takeoff_altitude_m_ > 0.0 ? takeoff_altitude_m_ : p_.takeoff_altitude_m);
      break;
    case NavState::kMission: start_mission_item(); break;
    case NavState::kReturn: {
      const Eigen::Vector3d p = state_.position_ned;
      const double z = std::min(p.z(), home_.z() - p_.rtl_altitude_m);
      return_phase_ = ReturnPhase::kClimb;
      autopilot_.go_to(Eigen::Vector3d(p.x(), p.y(), z));
      break;
    }
  }
}

void Commander::sequence_modes() {
  const Eigen::Vector3d& p = state_.position_ned;
  if (nav_ == NavState::kTakeoff && !autopilot_.landed() &&
      -(p.z() - home_.z()) >= takeoff_altitude_m_ - kTakeoffAcceptance) {
    nav_ = NavState::kLoiter;
    status(MavSeverity::info, "Takeoff complete, Mode: Hold");
    autopilot_.hold();
  }
  if (nav_ == NavState::kMission) sequence_mission();
  if (nav_ == NavState::kReturn && !autopilot_.landed()) {
    const double return_z = std::min(home_.z() - p_.rtl_altitude_m, p.z());
    if (return_phase_ == ReturnPhase::kClimb && p.z() <= home_.z() - p_.rtl_altitude_m + kTakeoffAcceptance) {
      return_phase_ = ReturnPhase::kCruise;
      autopilot_.go_to(Eigen::Vector3d(home_.x(), home_.y(), return_z));
    } else if (return_phase_ == ReturnPhase::kCruise &&
               (p.head<2>() - home_.head<2>()).norm() < kReturnAcceptance) {
      return_phase_ = ReturnPhase::kLand;
      autopilot_.land();
    }
  }
}

vehicle::Kp2Inputs Commander::update(const control::VehicleState& s, double dt, double now_s) {
  now_s_ = now_s;
  state_ = s;
  have_state_ = true;
  if (armed_ && !autopilot_.armed()) {
    armed_ = false;  // the controller disarmed itself
    status(MavSeverity::info, "Disarmed by the flight controller");
  }
  // Offboard loss: COM_OF_LOSS_T without an accepted setpoint leaves Offboard for COM_OBL_RC_ACT.
  if (armed_ && nav_ == NavState::kOffboard && now_s - last_setpoint_s_ > p_.of_loss_timeout_s) {
    failsafe_ = true;
    status(MavSeverity::warning, "Failsafe: no offboard signal, activating " +
                                     std::string(name(loss_target(p_.of_loss_action))));
    set_nav(loss_target(p_.of_loss_action), now_s);
  }
  if (armed_) {
    sequence_modes();
    if (!autopilot_.landed()) {
      flown_since_arming_ = true;
      landed_since_s_ = -1.0;
    } else {
      if (landed_since_s_ < 0.0) landed_since_s_ = now_s;
      const double limit = flown_since_arming_ ? p_.disarm_land_s : p_.disarm_preflight_s;
      if (limit > 0.0 && now_s - landed_since_s_ >= limit) {
        disarm(flown_since_arming_ ? "Disarmed by landing" : "Disarmed: no takeoff after arming");
      }
    }
  }
  return autopilot_.update(s, dt);
}

// ---- Mission (PX4 navigator's mission block, multicopter only) ----

MissionState Commander::mission_state() const {
  if (mission_.empty()) return MissionState::kNoMission;
  if (!mission_started_) return MissionState::kNotStarted;
  if (mission_phase_ == MissionPhase::kDone) return MissionState::kComplete;
  return nav_ == NavState::kMission ? MissionState::kActive : MissionState::kPaused;
}

void Commander::store_mission(std::vector<mavlink::MissionItemInt> items) {
  mission_ = std::move(items);
  mission_seq_ = 0;
  mission_started_ = false;
  mission_phase_ = MissionPhase::kDone;
  if (nav_ == NavState::kMission && armed_) {
    if (mission_.empty()) {
      set_nav(NavState::kLoiter, now_s_);  // PX4 leaves a mission that was cleared under it for Hold
    } else {
      apply_nav();
    }
  }
}

bool Commander::set_mission_current(std::uint16_t seq) {
  if (seq >= mission_.size()) return false;
  mission_seq_ = seq;
  if (nav_ == NavState::kMission && armed_) start_mission_item();
  return true;
}

void Commander::start_mission_item() {
  mission_started_ = true;
  if (mission_seq_ >= mission_.size()) {
    if (mission_phase_ != MissionPhase::kDone) status(MavSeverity::info, "Mission finished, loitering");
    mission_phase_ = MissionPhase::kDone;
    autopilot_.hold();
    return;
  }
  const mavlink::MissionItemInt& item = mission_[mission_seq_];
  const auto cmd = static_cast<MavCmd>(item.command);
  if (cmd == MavCmd::nav_return_to_launch) {
    mission_item_done();
    set_nav(NavState::kReturn, now_s_);
    return;
  }
  const Eigen::Vector3d& here = state_.position_ned;
  mission_target_ = mission_target(p_, item, home_, here);
  const double target_height = home_.z() - mission_target_.z();
  if (cmd == MavCmd::nav_takeoff || (autopilot_.landed() && cmd != MavCmd::nav_land)) {
    // On the ground a multicopter mission climbs first: to the takeoff item's altitude, else to the higher of
    // MIS_TAKEOFF_ALT and the first waypoint's.
    mission_climb_m_ = cmd == MavCmd::nav_takeoff ? std::max(target_height, kTakeoffAcceptance + 0.1)
                                                  : std::max(target_height, p_.takeoff_altitude_m);
    mission_phase_ = MissionPhase::kClimb;
    if (autopilot_.landed()) {
      autopilot_.takeoff(mission_climb_m_);
    } else {
      autopilot_.go_to(Eigen::Vector3d(here.x(), here.y(), home_.z() - mission_climb_m_));
    }
    return;
  }
  mission_phase_ = MissionPhase::kFly;
  if (cmd == MavCmd::nav_land) mission_target_.z() = here.z();  // fly over the spot at this height, then land
  autopilot_.go_to(mission_target_);
}

void Commander::mission_item_done() {
  reached_.push_back(mission_seq_);
  ++mission_seq_;
}

void Commander::sequence_mission() {
  if (!armed_) return;
  const Eigen::Vector3d& p = state_.position_ned;
  const mavlink::MissionItemInt* item = mission_seq_ < mission_.size() ? &mission_[mission_seq_] : nullptr;
  switch (mission_phase_) {
    case MissionPhase::kClimb:
      if (!autopilot_.landed() && home_.z() - p.z() >= mission_climb_m_ - kTakeoffAcceptance) {
        if (item && static_cast<MavCmd>(item->command) == MavCmd::nav_takeoff) {
          mission_item_done();
          start_mission_item();
        } else {
          mission_phase_ = MissionPhase::kFly;
          autopilot_.go_to(mission_target_);
        }
      }
      break;
    case MissionPhase::kFly: {
      if (!item) break;
      const double radius = item->param2 > 0.0F ? double{item->param2} : p_.acceptance_radius_m;
      const bool there = (p.head<2>() - mission_target_.head<2>()).norm() <= radius &&
                         std::fabs(p.z() - mission_target_.z()) <= p_.altitude_radius_m;
      if (!there) break;
      if (static_cast<MavCmd>(item->command) == MavCmd::nav_land) {
        mission_phase_ = MissionPhase::kLand;
        autopilot_.land();
      } else if (item->param1 > 0.0F) {
        mission_phase_ = MissionPhase::kHold;
        mission_hold_until_s_ = now_s_ + double{item->param1};
      } else {
        mission_item_done();
        start_mission_item();
      }
      break;
    }
    case MissionPhase::kHold:
      if (now_s_ >= mission_hold_until_s_) {
        mission_item_done();
        start_mission_item();
      }
      break;
    case MissionPhase::kLand:
      if (autopilot_.landed()) {
        mission_item_done();
        mission_phase_ = MissionPhase::kDone;
        status(MavSeverity::info, "Mission finished, landed");
      }
      break;
    case MissionPhase::kDone: break;
  }
}

}  // namespace vdt::px4sim
