# d2p-gateway: the D2P bridge (docs/D2P_GATEWAY.md). Streams each twin to its aircraft as MAVLink
# SET_POSITION_TARGET_LOCAL_NED (PX4 Offboard) and brings the telemetry back. Every key is checked at start; an
# unknown key or a value out of range stops it with file, line, key and reason. SI units.
d2p_gateway:
  vehicles:
    - vehicle_id: kp2-1                # the bus key of the twin (vdt/twin/vehicle_state) and of the aircraft
      aircraft:
        address: 127.0.0.1             # a client socket sends here; the aircraft (PX4 / vehicle-sim) locks onto us
        port: 14580                    # PX4 SITL's offboard/API link, vehicle-sim's default
        sysid: 1                       # the aircraft's MAV_SYS_ID / MAV_COMP_ID
        compid: 1
  gateway:                             # our MAVLink identity: a GCS (HEARTBEAT type 6, autopilot 8, at 1 Hz)
    sysid: 245                         # not 255: QGroundControl's default, so both can share a router
    compid: 190
  stream_rate_hz: 30                   # the seed's D2P rate; PX4 needs >= 2 Hz
  setpoint_trigger: twin_arrival       # twin_arrival: each stream slot's setpoint leaves on the arrival of the twin
                                       # sample that falls due (timer fallback if none) | timer: a fixed 30 Hz tick
                                       # samples the newest twin state (docs/D2P_GATEWAY.md, measured both ways)
  twin_arrival_grace: 0.3              # twin_arrival: the fallback sends this fraction of a period after the slot
                                       # is due (0.05..0.45; 0.3 = 10 ms at 30 Hz)
  type_mask: position_velocity_yaw     # position_velocity_yaw (0x09C0) | velocity_yaw (0x09C7) | position_yaw (0x09F8)
  firmware_limits:                     # the aircraft's envelope; no setpoint ever exceeds it
    max_horizontal_speed_mps: 3.0      # MPC_XY_VEL_MAX (the seed's firmware limit)
    max_up_speed_mps: 3.0              # MPC_Z_VEL_MAX_UP
    max_down_speed_mps: 1.5            # MPC_Z_VEL_MAX_DN
    max_horizontal_lead_m: 3.0         # position setpoint at most this far from the aircraft (~ v_max / MPC_XY_P)
    max_up_lead_m: 3.0                 # ~ MPC_Z_VEL_MAX_UP / MPC_Z_P
    max_down_lead_m: 1.5
  stale_threshold_s: 0.3               # a twin state older than this is never sent: Hold instead
  telemetry_timeout_s: 1.5             # link down after this long without telemetry
  pre_stream_s: 1.0                    # setpoints stream this long before DO_SET_MODE Offboard
  confirm_timeout_s: 3.0               # after an ACCEPTED mode/arm, the HEARTBEAT must show it within this
  engagement_loss_grace_s: 3.0         # engaged but out of Offboard / disarmed this long: disengaged
  command_retry_s: 0.5                 # COMMAND_LONG resent after this without an ACK (confirmation + 1)
  command_attempts: 5
  auto_engage: false                   # true: engage once as soon as twin and aircraft are ready
  disengage_action: hold               # hold | land: what the aircraft is told when the gateway stops while engaged
  land_with_twin: true                 # the engaged twin touched down: hand the aircraft to AUTO.LAND (touchdown, disarm)
  lead:                                # send the twin's state this far ahead (docs/D2P_GATEWAY.md "Setpoint lead")
    mode: adaptive                     # off | fixed | adaptive (the aircraft's response lag, estimated from telemetry)
    lead_s: 0.3                        # fixed: the lead; adaptive: until the first estimate
    max_lead_s: 0.6                    # never more than this; the led setpoint still obeys firmware_limits
  twin_service: flight-dynamics        # the ServiceHealth that must be RUNNING for setpoints to flow
  require_twin_health: true
  link_status_rate_hz: 2               # vdt/d2p/link_status, and on every change of engagement/link/armed/mode
  realtime_priority: 20                # the setpoint stream's thread at SCHED_FIFO 20 (0: the default policy);
                                       # refused without CAP_SYS_NICE or RLIMIT_RTPRIO: event d2p.not_realtime
  allow_remote: false                  # true to reach a non-loopback aircraft address
  # signing:
  #   key_file: /etc/vdt/d2p-signing.key # 64 hex digits, mode 600; then every frame is signed and must be signed
