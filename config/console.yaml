# console: the operator's web console (docs/VR_CONSOLE.md). Every key is checked at start. SI units.
console:
  vehicle_id: kp2-1
  operator_id: console
  bind_address: 127.0.0.1          # anything else needs allow_remote: true (the socket flies the vehicle)
  port: 8080
  renderer_url: http://127.0.0.1:8090   # the vr-renderer the page shows
  command_rate_hz: 20              # OperatorCommand rate while the dead-man is held
  input_timeout_s: 0.3             # no input from the page for this long while held: hold
  status_rate_hz: 10
  stale_after_s: 0.5               # twin state older than this is shown stale
  link_stale_after_s: 2.0
  takeoff_altitude_m: 10
  confirm_timeout_s: 10            # an engage request must be confirmed within this
  max_message_bytes: 4096
  max_messages_per_s: 60
  limits:
    max_horizontal_speed_mps: 3.0  # full stick (the aircraft's MPC_XY_VEL_MAX)
    max_vertical_speed_mps: 1.5
    max_yaw_rate_deg_s: 45
