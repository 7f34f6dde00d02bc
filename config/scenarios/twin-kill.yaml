# Fault: the twin dies mid-flight (docs/SCENARIO.md, "Faults"). After take-off and a northbound leg at 3 m/s,
# flight-dynamics is killed with SIGKILL. The gateway must stop streaming and command Hold; the aircraft must be
# in Hold within COM_OF_LOSS_T (config/vehicle-sim.yaml) plus timing.fault_margin_s, and no setpoint may reach
# it after the twin's newest state went stale (the gateway's stale_threshold_s). Then the aircraft lands on
# its own (AUTO.LAND through the gateway). Judged at the aircraft's side of the link, hence the relay.
#   build/bin/vdt-scenario --config config/scenarios/twin-kill.yaml
scenario:
  vehicle_id: kp2-1
  operator_id: scenario
  aircraft_port: 14580
  services:
    vehicle_sim: ../vehicle-sim.yaml
    aerodb_service: ../aerodb-service.yaml
    flight_dynamics: ../flight-dynamics.yaml
    d2p_gateway: ../d2p-gateway.yaml
    recorder: ../recorder.yaml
  link:
    relay: true               # the gateway talks to the aircraft through the scenario's relay
  timing:
    health_timeout_s: 30
    engage_timeout_s: 20
    stop_timeout_s: 10
    command_resend_s: 1.0
    fault_margin_s: 0.5       # Hold within COM_OF_LOSS_T + this
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 5}
    - {name: twin-dies, kind: kill_twin, duration_s: 4}
    - {name: down, kind: aircraft_land, duration_s: 30}
