# vehicle-sim: the KP-2 stand-in that speaks MAVLink over UDP like PX4 SITL (docs/VEHICLE_SIM.md).
# Every key is checked at start: an unknown key or a value out of range stops it with file, line, key and
# reason (exit 78). Angles in degrees (keys ending _deg), everything else SI. Relative paths are relative to
# this file.
vehicle_sim:
  link:
    address: 127.0.0.1          # loopback only
    port: 14580                 # PX4 SITL's offboard/API link (instance 0); 0 = any free port (logged)
    peer_timeout_s: 5           # a silent peer is replaced by the next sender after this
  gcs_link:                     # PX4 SITL's ground-station link (QGroundControl, or mavlink-router's 14550 side)
    enabled: false              # or --gcs-port N; the GCS must send first (its 1 Hz heartbeat does)
    address: 127.0.0.1
    port: 18570
  px4:                          # PX4 parameters by name (docs/VEHICLE_SIM.md lists every one with its range)
    MAV_SYS_ID: 1
    MAV_COMP_ID: 1
    COM_OF_LOSS_T: 1.0          # s without setpoints before leaving Offboard
    COM_OBL_RC_ACT: hold        # hold | land | return (PX4 5 / 4 / 3)
    COM_DISARM_PRFLT: 10.0      # s armed on the ground without takeoff; <= 0 never
    COM_DISARM_LAND: 2.0        # s after landing
    MPC_XY_VEL_MAX: 3.0         # the seed's firmware speed limit
    MPC_Z_VEL_MAX_UP: 3.0
    MPC_Z_VEL_MAX_DN: 1.5
    MPC_LAND_SPEED: 0.7
    MIS_TAKEOFF_ALT: 2.5
    RTL_RETURN_ALT: 10.0
  home:                         # geodetic point of the local NED origin (GLOBAL_POSITION_INT)
    lat_deg: 35.4
    lon_deg: 138.26
    alt_m: 100.0
  vehicle_file: vehicles/kp2-physical.yaml
  signing:
    mode: off                   # off | optional | required (then key_file: 64 hex digits, readable by this service only)
  loop:
    physics_rate_hz: 250        # flight model and autopilot
    speed: 1.0                  # simulated seconds per wall-clock second
  actuators:
    delay_s: 0.02               # command transport delay (ESC/servo bus)
  telemetry:
    latency_s: 0.01             # every outgoing frame, acks included
    noise:                      # 1 sigma, white
      position_m: 0.02
      velocity_mps: 0.02
      attitude_deg: 0.1
      body_rate_deg_s: 0.2
      airspeed_mps: 0.1
      battery_voltage_v: 0.02
      seed: 7
  wind:
    steady_ned_mps: [1.0, 0.5, 0.0]   # air velocity (blowing toward), m/s
    turbulence:
      enabled: true
      wind_speed_20ft_mps: 2.0  # Dryden W20 (light turbulence is 7.7)
      seed: 11
  initial:
    state_of_charge: 0.9
    heading_deg: 0.0
