# flight-dynamics: the digital twins. Paths are relative to this file.
flight_dynamics:
  mode: realtime            # or lockstep: as fast as possible (tests, batch runs)
  state_rate_hz: 100
  control_rate_hz: 500      # a multiple of state_rate_hz: states leave on an even grid
  workers: auto             # threads the twins are spread over: auto (one per core) or 1..256
  realtime_priority: 20     # the workers at SCHED_FIFO 20, as PX4 runs its modules (0: the default policy);
                            # refused without CAP_SYS_NICE or RLIMIT_RTPRIO: logged, event twins.not_realtime
  # The AeroDB comes from aerodb-service over the bus (the one it announces active, or aerodb_id: ID);
  # aerodb_file: PATH flies a file instead, for a run without aerodb-service.
  gains: control/kp2_gains.yaml
  envelope:
    max_speed_mps: 30
    max_climb_mps: 5
    max_altitude_m: 120
    max_distance_m: 5000
  vehicles:
    - id: kp2-1
      start_ned_m: [0, 0, 0]
      yaw_deg: 0
      origin: {latitude_deg: 37.5407, longitude_deg: 127.0793, altitude_m: 40}   # Konkuk University, Seoul
