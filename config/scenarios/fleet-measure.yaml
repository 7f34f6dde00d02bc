# How many aircraft can be flown at once (docs/SCENARIO.md, "How many aircraft at once"): a short flight for
# every vehicle of the fleet (take-off to 4 m, 8 s north, 8 s east, hold, land), run with --fleet N for growing N;
# the report's worst-case block and "vehicles at 30 Hz" line are the figures. Free ports (aircraft_port: 0).
#   build/bin/vdt-scenario --config config/scenarios/fleet-measure.yaml --fleet 20 --output-dir runs/fleet-20
scenario:
  vehicle_id: kp2-1
  operator_id: scenario
  aircraft_port: 0
  services:
    vehicle_sim: ../vehicle-sim.yaml
    aerodb_service: ../aerodb-service.yaml
    flight_dynamics: ../flight-dynamics.yaml
    d2p_gateway: ../d2p-gateway.yaml
    recorder: ../recorder.yaml
  fleet:
    count: 10
    spacing_ned_m: [0, 30, 0]
    report_plots_max: 0       # the figures are the point; vdt report per vehicle would add minutes at 20
  timing:
    health_timeout_s: 90
    engage_timeout_s: 60
    stop_timeout_s: 20
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 4, duration_s: 20}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 8}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 8}
    - {name: hold, kind: hold, duration_s: 3}
    - {name: land, kind: land, duration_s: 30}
