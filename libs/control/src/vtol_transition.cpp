#include "vdt/control/vtol_transition.hpp"

#include <algorithm>
#include <cmath>

#include "vdt/control/errors.hpp"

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

void VtolParams::validate() const {
  require_in("vtol.tilt_mc", tilt_mc, 0.0, 1.0);
  require_in("vtol.tilt_trans", tilt_trans, tilt_mc, 1.0);
  require_in("vtol.tilt_fw", tilt_fw, tilt_trans, 1.0);
  require_in("vtol.f_trans_dur_s", f_trans_dur_s, 0.1, 60.0);
  require_in("vtol.arsp_blend_mps", arsp_blend_mps, 0.0, 50.0);
  require_in("vtol.arsp_trans_mps", arsp_trans_mps, arsp_blend_mps + 0.1, 60.0);
  require_in("vtol.trans_min_tm_s", trans_min_tm_s, 0.0, 60.0);
  require_in("vtol.f_tr_ol_tm_s", f_tr_ol_tm_s, 0.0, 60.0);
  require_in("vtol.trans_timeout_s", trans_timeout_s, trans_min_tm_s, 120.0);
  require_in("vtol.trans_p2_dur_s", trans_p2_dur_s, 0.0, 30.0);
  require_in("vtol.bt_tilt_dur_s", bt_tilt_dur_s, 0.0, 30.0);
  require_in("vtol.b_trans_dur_s", b_trans_dur_s, 0.1, 120.0);
  require_in("vtol.b_trans_ramp_s", b_trans_ramp_s, 0.0, 30.0);
  require_in("vtol.b_dec_mss", b_dec_mss, 0.1, 10.0);
  require_in("vtol.b_dec_i", b_dec_i, 0.0, 10.0);
  require_in("vtol.b_pitch_max_deg", b_pitch_max_rad, 0.0, 0.6);
  require_in("vtol.b_exit_speed_mps", b_exit_speed_mps, 0.0, 30.0);
  require_in("vtol.transition_pitch_deg", transition_pitch_rad, -0.3, 0.3);
  require_in("vtol.tilt_tolerance", tilt_tolerance, 0.0, 0.5);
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
