# KP-2 autopilot gains and limits (libs/control, docs/CONTROL.md). Loaded by control::load_control_gains_file;
# every key is optional (the defaults in code equal these values, a test checks it) and unknown keys are rejected.
# PX4 parameter names are given where a value has a PX4 counterpart. Angles in degrees (keys ending in _deg).
multicopter:
  position:
    xy_p: 0.95                # MPC_XY_P
    z_p: 1.0                  # MPC_Z_P
    xy_vel_max_mps: 12.0      # MPC_XY_VEL_MAX
    z_vel_max_up_mps: 3.0     # MPC_Z_VEL_MAX_UP
    z_vel_max_down_mps: 1.5   # MPC_Z_VEL_MAX_DN
    acc_hor_max_mps2: 3.0     # MPC_ACC_HOR (velocity setpoint slew)
    acc_up_max_mps2: 4.0      # MPC_ACC_UP_MAX
    acc_down_max_mps2: 3.0    # MPC_ACC_DOWN_MAX
  velocity:
    xy_p: 1.8                 # MPC_XY_VEL_P_ACC
    xy_i: 0.4                 # MPC_XY_VEL_I_ACC
    xy_d: 0.2                 # MPC_XY_VEL_D_ACC
    z_p: 4.0                  # MPC_Z_VEL_P_ACC
    z_i: 2.0                  # MPC_Z_VEL_I_ACC
    z_d: 0.0                  # MPC_Z_VEL_D_ACC
    derivative_cutoff_hz: 5.0
    integral_max_mps2: 4.0
  thrust:
    hover_thrust: 0.43        # MPC_THR_HOVER: 116 N of 4 x 67.3 N
    thrust_min: 0.10          # MPC_THR_MIN
    thrust_max: 0.90          # MPC_THR_MAX
    tilt_max_deg: 45.0        # MPC_TILTMAX_AIR
    xy_thrust_margin: 0.05    # MPC_THR_XY_MARG
  attitude:
    roll_p: 5.0               # MC_ROLL_P
    pitch_p: 5.0              # MC_PITCH_P
    yaw_p: 2.8                # MC_YAW_P
    yaw_weight: 0.4           # MC_YAW_WEIGHT
    roll_rate_max_deg_s: 220.0
    pitch_rate_max_deg_s: 220.0
    yaw_rate_max_deg_s: 200.0
  rate:                       # normalised torque; 1 = torque_scale_nm
    torque_scale_nm: [20.0, 20.0, 4.0]
    derivative_cutoff_hz: 30.0
    roll: {p: 0.47, i: 1.0, d: 0.01, ff: 0.0, integral_limit: 0.3}
    pitch: {p: 1.2, i: 2.5, d: 0.02, ff: 0.0, integral_limit: 0.3}
    yaw: {p: 1.8, i: 1.0, d: 0.0, ff: 0.0, integral_limit: 0.3}
fixed_wing:
  tecs:
    airspeed_trim_mps: 25.0   # FW_AIRSPD_TRIM
    airspeed_min_mps: 15.0    # FW_AIRSPD_MIN
    airspeed_max_mps: 30.0    # FW_AIRSPD_MAX
    altitude_gain: 0.2        # 1 / FW_T_ALT_TC
    airspeed_gain: 0.2        # 1 / FW_T_TAS_TC
    climb_max_mps: 3.0        # FW_T_CLMB_MAX
    sink_max_mps: 3.0         # FW_T_SINK_MAX
    acceleration_max_mps2: 2.0
    thrust_trim_n: 10.6       # airplane-mode trim at 25 m/s (libs/trim)
    thrust_max_n: 90.0
    thrust_damping: 1.0
    thrust_integral: 0.3
    speed_weight: 0.5         # FW_T_SPDWEIGHT
    pitch_trim_deg: 0.0
    pitch_damping: 0.5
    pitch_integral: 0.1
    pitch_min_deg: -15.0      # FW_P_LIM_MIN
    pitch_max_deg: 15.0       # FW_P_LIM_MAX
    mass_kg: 11.828
  l1:
    period_s: 15.0            # FW_L1_PERIOD
    damping: 0.75             # FW_L1_DAMPING
    roll_max_deg: 30.0        # FW_R_LIM
  attitude:
    roll_time_constant_s: 0.4   # FW_R_TC
    pitch_time_constant_s: 0.4  # FW_P_TC
    roll_rate_max_deg_s: 60.0
    pitch_rate_max_deg_s: 45.0
    yaw_rate_max_deg_s: 45.0
  navigation:
    loiter_radius_m: 150.0        # NAV_LOITER_RAD: 25 m/s needs 23 deg of bank on it (roll limit 30 deg)
    loiter_direction: clockwise   # clockwise | counter-clockwise, seen from above
    velocity_deadband_mps: 1.0    # velocity commands slower than this keep the course at trim airspeed
    target_change_m: 1.0          # a position target moved further than this is a new line
    course_lock_deg: 5.0          # velocity mode: the line is locked once the turn to a new course is this close
  rate:
    torque_scale_nm: [20.0, 20.0, 5.0]
    derivative_cutoff_hz: 30.0
    roll: {p: 0.4, i: 0.5, d: 0.0, ff: 0.1, integral_limit: 0.3}
    pitch: {p: 0.8, i: 0.8, d: 0.0, ff: 0.2, integral_limit: 0.3}
    yaw: {p: 0.8, i: 0.3, d: 0.0, ff: 0.0, integral_limit: 0.3}
vtol:                         # PX4 tilt: 0 rotors up .. 1 rotors forward
  tilt_mc: 0.0                # VT_TILT_MC
  tilt_trans: 0.5             # VT_TILT_TRANS (PX4 default 0.4)
  tilt_fw: 1.0                # VT_TILT_FW
  f_trans_dur_s: 5.0          # VT_F_TRANS_DUR
  arsp_blend_mps: 12.0        # VT_ARSP_BLEND
  arsp_trans_mps: 17.0        # VT_ARSP_TRANS
  trans_min_tm_s: 2.0         # VT_TRANS_MIN_TM
  f_tr_ol_tm_s: 6.0           # VT_F_TR_OL_TM
  trans_timeout_s: 15.0       # VT_TRANS_TIMEOUT
  trans_p2_dur_s: 0.5         # VT_TRANS_P2_DUR
  bt_tilt_dur_s: 1.0          # VT_BT_TILT_DUR
  b_trans_dur_s: 10.0         # VT_B_TRANS_DUR
  b_trans_ramp_s: 0.5
  b_dec_mss: 2.0              # VT_B_DEC_MSS
  b_dec_i: 0.1                # VT_B_DEC_I
  b_pitch_max_deg: 17.0       # back-transition pitch-up limit (PX4: 0.3 rad, 17.2 deg)
  b_exit_speed_mps: 6.0       # MPC_XY_CRUISE role: ground speed that ends the back transition (tilt back)
  transition_pitch_deg: 4.0
  tilt_tolerance: 0.03
allocation:
  aileron_max_deg: 20.0
  elevator_max_deg: 20.0
  rudder_max_deg: 5.0
  differential_tilt_max_deg: 10.0   # left-right front tilt difference for yaw (CA_SV_TL*_CT = yaw); 0 = off
  cl_delta_a: -0.167          # per rad, KP-2 AeroDB at alpha = beta = 0, 25 m/s
  cm_delta_e: -1.41
  cn_delta_r: -0.0529
  wing_area_m2: 0.8544
  span_m: 2.0
  chord_m: 0.2995
lift:
  cl0: 0.36
  cl_alpha: 4.4
  cl_max: 1.05
  min_airspeed_mps: 3.0
modes:
  takeoff_speed_mps: 1.5      # MPC_TKO_SPEED
  takeoff_done_m: 0.3         # Takeoff ends in Hold within this of its altitude (PX4: AUTO.TAKEOFF -> AUTO.LOITER)
  land_speed_mps: 0.7         # MPC_LAND_SPEED
  waypoint_acceptance_m: 1.0
  default_speed_mps: 3.0
  yaw_rate_max_deg_s: 45.0
  hold_lock_speed_mps: 0.5    # hold after a back transition: brake, lock the position below this speed
  land_detector:
    vertical_speed_max_mps: 0.25    # LNDMC_Z_VEL_MAX
    horizontal_speed_max_mps: 0.5   # LNDMC_XY_VEL_MAX
    thrust_fraction: 0.75
    ground_contact_time_s: 0.3
    landed_time_s: 1.0
    takeoff_height_m: 0.3
