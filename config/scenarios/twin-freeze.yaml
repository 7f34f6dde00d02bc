# Fault: the twin stands still (docs/SCENARIO.md, "Faults"). After take-off and a northbound leg at 3 m/s,
# flight-dynamics is stopped with SIGSTOP for 3 s (longer than the stream's 1 s liveliness lease and the
# gateway's stale_threshold_s), then continued with SIGCONT. While it stands still the aircraft must be in Hold
# within COM_OF_LOSS_T plus timing.fault_margin_s with no setpoint from a stale state, as for a dead twin; after
# it goes on, its states must flow again within 5 s and the gateway must not take the aircraft back by itself.
# Then the operator engages again, flies east and lands. Judged at the aircraft's side of the link (the relay).
#   build/bin/vdt-scenario --config config/scenarios/twin-freeze.yaml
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
    relay: true
  timing:
    health_timeout_s: 30
    engage_timeout_s: 20
    stop_timeout_s: 10
    command_resend_s: 1.0
    fault_margin_s: 0.5
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 4}
    - {name: twin-stands-still, kind: freeze_twin, duration_s: 3}
    - {name: engage-again, kind: engage, duration_s: 30}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 4}
    - {name: hold, kind: hold, duration_s: 2}
    - {name: land, kind: land, duration_s: 25}
