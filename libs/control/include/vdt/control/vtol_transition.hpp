#pragma once
// Tilt-rotor VTOL state machine (PX4 vtol_att_control Tiltrotor, adapted to the KP-2): it schedules the
// front tilt, the multicopter authority weight and the allocation rows. Tilts are PX4-normalised here
// (0 = rotors up .. 1 = forward) and converted to the paper's delta_t for the actuators.
#include <string_view>

#include "vdt/control/param_table_fwd.hpp"

namespace vdt::control {

enum class VtolState { kMultirotor, kTransitionToFw, kFixedWing, kTransitionToMc };
std::string_view name(VtolState s) noexcept;
// Why the last back transition ended: slow enough with the tilt back (PX4's criterion), or VT_B_TRANS_DUR.
enum class BackTransitionEnd { kNone, kSpeedReached, kTimeout };
std::string_view name(BackTransitionEnd e) noexcept;
int mavlink_vtol_state(VtolState s) noexcept;  // EXTENDED_SYS_STATE.vtol_state: MC 3, FW 4, to FW 1, to MC 2

struct VtolParams {
  double tilt_mc = 0.0;            // VT_TILT_MC
  double tilt_trans = 0.5;         // VT_TILT_TRANS (PX4 0.4; the KP-2 needs 45 deg to pass 17 m/s)
  double tilt_fw = 1.0;            // VT_TILT_FW
  double f_trans_dur_s = 5.0;      // VT_F_TRANS_DUR: phase 1 tilt ramp
  double arsp_blend_mps = 12.0;    // VT_ARSP_BLEND (KP-2: stall ~14 m/s, see docs/CONTROL.md)
  double arsp_trans_mps = 17.0;    // VT_ARSP_TRANS
  double trans_min_tm_s = 2.0;     // VT_TRANS_MIN_TM
  double f_tr_ol_tm_s = 6.0;       // VT_F_TR_OL_TM (no airspeed)
  double trans_timeout_s = 15.0;   // VT_TRANS_TIMEOUT
  double trans_p2_dur_s = 0.5;     // VT_TRANS_P2_DUR (the 15 deg/s actuator takes longer; see docs)
  double bt_tilt_dur_s = 1.0;      // VT_BT_TILT_DUR
  double b_trans_dur_s = 10.0;     // VT_B_TRANS_DUR
  double b_trans_ramp_s = 0.5;     // throttle to zero at the start of the back transition
  double b_dec_mss = 2.0;          // VT_B_DEC_MSS
  double b_dec_i = 0.1;  // VT_B_DEC_I: pitch-up integral of the deceleration error [rad/s per m/s^2]
  double b_pitch_max_rad = 0.29670597283903605;  // 17 deg: braking pitch-up limit (PX4 VtolType: 0.3 rad)
  double b_exit_speed_mps = 6.0;  // MPC_XY_CRUISE role: ends below this ground speed, tilt back
  double transition_pitch_rad = 0.06981317007977318;  // 4 deg: keeps the wing lifting while it speeds up
  double tilt_tolerance = 0.03;    // measured tilt "at" its target (PX4 units, ~3 deg)
  static const ParamSet<VtolParams>& table();  // keys, units, bounds (param_table.hpp)
  void validate() const;
};

struct VtolSchedule {
  double tilt_px4 = 0.0;      // front tilt command
  double mc_weight = 1.0;     // roll/yaw (and pitch) rate-control authority of the multicopter loops
  double weight_x = 0.0;      // allocation row weights (forward force, vertical force)
  double weight_z = 1.0;
  double rear_limit = 1.0;    // rear rotor upper bound
  double pitch_sp = 0.0;         // transition pitch setpoint (phase 1; phase 2 blends into TECS)
  double tecs_pitch_share = 0.0;  // how much of the TECS pitch is used
  double fw_thrust_scale = 0.0;  // share of the TECS thrust passed on (0 in MC, ramps in transitions)
  double differential_tilt_share = 1.0;  // yaw by differential tilt: 1 rotors up .. 0 rotors forward / FW
};

class VtolStateMachine {
 public:
  explicit VtolStateMachine(const VtolParams& p);
  bool request_fixed_wing(double time_s);   // false if not in MC
  bool request_multirotor(double time_s);   // false if already MC / transitioning to MC
  // measured_tilt_px4 NaN = unknown; airspeed NaN = no sensor (open-loop timing). ground_speed: horizontal
  // (the back-transition exit test; PX4 takes its forward part, the whole of it also covers a sideways
  // drift).
  VtolSchedule update(double time_s, double airspeed, double ground_speed, double measured_tilt_px4);
  VtolState state() const { return state_; }
  bool in_phase2() const { return phase2_; }
  BackTransitionEnd back_transition_end() const { return back_end_; }
  double back_transition_duration_s() const { return back_duration_; }
  const VtolParams& params() const { return p_; }

 private:
  VtolParams p_;
  VtolState state_ = VtolState::kMultirotor;
  double t_start_ = 0.0;
  double t_phase2_ = 0.0;
  bool phase2_ = false;
  double tilt_at_start_ = 0.0;
  double last_tilt_cmd_ = 0.0;
  BackTransitionEnd back_end_ = BackTransitionEnd::kNone;
  double back_duration_ = 0.0;
};

}  // namespace vdt::control
