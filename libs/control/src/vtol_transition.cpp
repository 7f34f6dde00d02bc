#include "vdt/control/vtol_transition.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/param_table.hpp"

namespace vdt::control {

std::string_view name(VtolState s) noexcept {
  switch (s) {
    case VtolState::kMultirotor: return "MC";
    case VtolState::kTransitionToFw: return "TRANSITION_TO_FW";
    case VtolState::kFixedWing: return "FW";
    case VtolState::kTransitionToMc: return "TRANSITION_TO_MC";
  }
  return "?";
}

std::string_view name(BackTransitionEnd e) noexcept {
  switch (e) {
    case BackTransitionEnd::kNone:
      return "none";
    case BackTransitionEnd::kSpeedReached:
      return "speed reached";
    case BackTransitionEnd::kTimeout:
      return "timeout";
  }
  return "?";
}

int mavlink_vtol_state(VtolState s) noexcept {
  switch (s) {
    case VtolState::kMultirotor: return 3;
    case VtolState::kTransitionToFw: return 1;
    case VtolState::kFixedWing: return 4;
    case VtolState::kTransitionToMc: return 2;
  }
  return 0;
}

const ParamSet<VtolParams>& VtolParams::table() {
  using P = VtolParams;
  using units::si;
  static const ParamSet<P> set{
      "vtol",
      "Tilt-rotor transitions (PX4 VT_* parameters; tilts PX4-normalised, 0 = rotors up .. 1 = forward).",
      {
          {"tilt_mc", &P::tilt_mc, si("-"), 0.0, 1.0, "VT_TILT_MC: tilt in multicopter flight"},
          {"tilt_trans", &P::tilt_trans, si("-"), 0.0, 1.0, "VT_TILT_TRANS: tilt of transition phase 1"},
          {"tilt_fw", &P::tilt_fw, si("-"), 0.0, 1.0, "VT_TILT_FW: tilt in fixed-wing flight"},
          {"f_trans_dur_s", &P::f_trans_dur_s, si("s"), 0.1, 60.0, "VT_F_TRANS_DUR: phase 1 tilt ramp"},
          {"arsp_blend_mps", &P::arsp_blend_mps, si("m/s"), 0.0, 50.0,
           "VT_ARSP_BLEND: airspeed where the wing starts taking over"},
          {"arsp_trans_mps", &P::arsp_trans_mps, si("m/s"), 0.0, 60.0, "VT_ARSP_TRANS: airspeed of phase 2"},
          {"trans_min_tm_s", &P::trans_min_tm_s, si("s"), 0.0, 60.0, "VT_TRANS_MIN_TM: shortest transition"},
          {"f_tr_ol_tm_s", &P::f_tr_ol_tm_s, si("s"), 0.0, 60.0,
           "VT_F_TR_OL_TM: transition time without airspeed"},
          {"trans_timeout_s", &P::trans_timeout_s, si("s"), 0.0, 120.0,
           "VT_TRANS_TIMEOUT: transition abandoned"},
          {"trans_p2_dur_s", &P::trans_p2_dur_s, si("s"), 0.0, 30.0, "VT_TRANS_P2_DUR: phase 2 tilt ramp"},
          {"bt_tilt_dur_s", &P::bt_tilt_dur_s, si("s"), 0.0, 30.0,
           "VT_BT_TILT_DUR: back-transition tilt ramp"},
          {"b_trans_dur_s", &P::b_trans_dur_s, si("s"), 0.1, 120.0,
           "VT_B_TRANS_DUR: longest back transition"},
          {"b_trans_ramp_s", &P::b_trans_ramp_s, si("s"), 0.0, 30.0,
           "throttle to zero at the start of the back transition"},
          {"b_dec_mss", &P::b_dec_mss, si("m/s^2"), 0.1, 10.0, "VT_B_DEC_MSS: braking deceleration"},
          {"b_dec_i", &P::b_dec_i, si("rad/s per m/s^2"), 0.0, 10.0,
           "VT_B_DEC_I: pitch-up integral of the deceleration error"},
          {"b_pitch_max_deg", &P::b_pitch_max_rad, units::kDeg, 0.0, 34.0, "braking pitch-up limit"},
          {"b_exit_speed_mps", &P::b_exit_speed_mps, si("m/s"), 0.0, 30.0,
           "back transition ends below this ground speed with the tilt back"},
          {"transition_pitch_deg", &P::transition_pitch_rad, units::kDeg, -15.0, 15.0,
           "pitch during the forward transition (keeps the wing lifting)"},
          {"tilt_tolerance", &P::tilt_tolerance, si("-"), 0.0, 0.5, "measured tilt counts as at its target"},
      },
      {},
      {{"tilt_trans", Relation::kAtLeast, "tilt_mc"},
       {"tilt_fw", Relation::kAtLeast, "tilt_trans"},
       {"arsp_trans_mps", Relation::kAtLeast, "arsp_blend_mps", 0.1},
       {"trans_timeout_s", Relation::kAtLeast, "trans_min_tm_s"}}};
  return set;
}

void VtolParams::validate() const {
  check_params(table(), *this, std::string(table().path));
}

VtolStateMachine::VtolStateMachine(const VtolParams& p) : p_(p), last_tilt_cmd_(p.tilt_mc) { p_.validate(); }

bool VtolStateMachine::request_fixed_wing(double t) {
  if (state_ != VtolState::kMultirotor) return state_ == VtolState::kFixedWing || state_ == VtolState::kTransitionToFw;
  state_ = VtolState::kTransitionToFw;
  t_start_ = t;
  phase2_ = false;
  return true;
}

bool VtolStateMachine::request_multirotor(double t) {
  if (state_ == VtolState::kMultirotor || state_ == VtolState::kTransitionToMc) return true;
  state_ = VtolState::kTransitionToMc;  // also aborts a front transition (PX4 does the same)
  t_start_ = t;
  tilt_at_start_ = last_tilt_cmd_;
  return true;
}

VtolSchedule VtolStateMachine::update(double t, double airspeed, double ground_speed, double measured_tilt) {
  VtolSchedule s;
  const double elapsed = t - t_start_;
  const bool have_airspeed = std::isfinite(airspeed);
  const double blend_range = p_.arsp_trans_mps - p_.arsp_blend_mps;
  const double fw_share = have_airspeed ? std::clamp((airspeed - p_.arsp_blend_mps) / blend_range, 0.0, 1.0) : 0.0;
  const double tilt_now = std::isfinite(measured_tilt) ? measured_tilt : last_tilt_cmd_;
  switch (state_) {
    case VtolState::kMultirotor:
      s.tilt_px4 = p_.tilt_mc;
      break;
    case VtolState::kTransitionToFw: {
      if (!phase2_) {
        const double ramp = std::clamp(elapsed / p_.f_trans_dur_s, 0.0, 1.0);
        s.tilt_px4 = p_.tilt_mc + ramp * (p_.tilt_trans - p_.tilt_mc);
        s.mc_weight = 1.0 - fw_share;
        s.fw_thrust_scale = 0.0;
        s.pitch_sp = fw_share * p_.transition_pitch_rad;
        const bool fast = have_airspeed ? (airspeed >= p_.arsp_trans_mps && elapsed >= p_.trans_min_tm_s)
                                        : elapsed >= p_.f_tr_ol_tm_s;
        if (fast) {
          phase2_ = true;
          t_phase2_ = t;
        } else if (elapsed > p_.trans_timeout_s) {
          // Timeout: back to multicopter (PX4 aborts the transition).
          state_ = VtolState::kTransitionToMc;
          t_start_ = t;
          tilt_at_start_ = s.tilt_px4;
        }
      }
      if (phase2_) {
        const double ramp = p_.trans_p2_dur_s > 0.0 ? std::clamp((t - t_phase2_) / p_.trans_p2_dur_s, 0.0, 1.0) : 1.0;
        s.tilt_px4 = p_.tilt_trans + ramp * (p_.tilt_fw - p_.tilt_trans);
        // Progress of the real actuator from the transition tilt to the fixed-wing tilt: the rows hand over
        // from vertical to forward force as the thrust axis turns.
        const double progress =
            std::clamp((tilt_now - p_.tilt_trans) / std::max(1e-6, p_.tilt_fw - p_.tilt_trans), 0.0, 1.0);
        // The rear rotors lift behind the CG: left at full authority while the front thrust turns forward they
        // pitch the nose down faster than the elevator can hold it, so their share falls quadratically and the
        // wing (TECS pitch) takes the altitude from the start of phase 2.
        const double remaining = (1.0 - progress) * (1.0 - progress);
        s.mc_weight = 0.0;
        s.weight_x = progress;
        s.weight_z = remaining;
        s.rear_limit = remaining;
        s.fw_thrust_scale = progress;
        s.pitch_sp = (1.0 - progress) * p_.transition_pitch_rad;
        s.tecs_pitch_share = 1.0;
        if (ramp >= 1.0 && tilt_now >= p_.tilt_fw - p_.tilt_tolerance) state_ = VtolState::kFixedWing;
      }
      break;
    }
    case VtolState::kFixedWing:
      s.tilt_px4 = p_.tilt_fw;
      s.mc_weight = 0.0;
      s.weight_x = 1.0;
      s.weight_z = 0.0;
      s.rear_limit = 0.0;
      s.fw_thrust_scale = 1.0;
      s.tecs_pitch_share = 1.0;
      break;
    case VtolState::kTransitionToMc: {
      const double ramp = p_.bt_tilt_dur_s > 0.0 ? std::clamp(elapsed / p_.bt_tilt_dur_s, 0.0, 1.0) : 1.0;
      s.tilt_px4 = tilt_at_start_ + ramp * (p_.tilt_mc - tilt_at_start_);
      const double throttle_ramp = p_.b_trans_ramp_s > 0.0 ? std::clamp(elapsed / p_.b_trans_ramp_s, 0.0, 1.0) : 1.0;
      s.fw_thrust_scale = 0.0;
      s.weight_x = 0.0;
      s.weight_z = 1.0;
      s.rear_limit = 1.0;
      s.mc_weight = std::max(throttle_ramp, 1.0 - fw_share);
      const bool tilted_back = tilt_now <= p_.tilt_mc + p_.tilt_tolerance;
      // PX4 Tiltrotor: the tilt must be back, then slow enough or out of time.
      const bool slow = ground_speed < p_.b_exit_speed_mps;
      if (tilted_back && (slow || elapsed > p_.b_trans_dur_s)) {
        state_ = VtolState::kMultirotor;
        back_end_ = slow ? BackTransitionEnd::kSpeedReached : BackTransitionEnd::kTimeout;
        back_duration_ = elapsed;
      }
      break;
    }
  }
  // The tilt's yaw lever shrinks as the rotors turn forward; in fixed wing the rudder and the differential
  // thrust take over.
  s.differential_tilt_share = state_ == VtolState::kFixedWing ? 0.0 : std::clamp(1.0 - tilt_now, 0.0, 1.0);
  last_tilt_cmd_ = s.tilt_px4;
  return s;
}

}  // namespace vdt::control
