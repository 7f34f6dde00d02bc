# The square of square.yaml flown with MAVLink 2 signing (docs/MAVLINK.md "Signing"): vdt-scenario makes a
# fresh key in the run directory (RUN/signing/kp2-1.key, mode 600), starts vehicle-sim with signing required
# and that key, and gives the same key to the gateway (vehicles[].signing.key_file). Every frame on the link
# is signed; the summary's figures are those of square.yaml. Paths are relative to this file.
scenario:
  vehicle_id: kp2-1
  operator_id: scenario
  aircraft_port: 0            # a free port, so that it can run beside another scenario
  signing: true
  services:
    vehicle_sim: ../vehicle-sim.yaml
    aerodb_service: ../aerodb-service.yaml
    flight_dynamics: ../flight-dynamics.yaml
    d2p_gateway: ../d2p-gateway.yaml
    recorder: ../recorder.yaml
  timing:
    health_timeout_s: 30
    engage_timeout_s: 20
    stop_timeout_s: 10
    command_resend_s: 1.0
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 8}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 8}
    - {name: south, kind: velocity, velocity_ned_mps: [-3, 0, 0], duration_s: 8}
    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 8}
    - {name: hold, kind: hold, duration_s: 4}
    - {name: land, kind: land, duration_s: 20}
