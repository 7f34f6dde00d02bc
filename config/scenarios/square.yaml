# The seed's pre-validation flight (docs/SCENARIO.md): the KP-2 twin takes off to 5 m, the operator flies a
# square with velocity commands at the firmware's 3 m/s (north, east, south, west, 8 s each), holds and lands;
# the aircraft (vehicle-sim, the "real aircraft" parameter set) follows through the D2P gateway at 30 Hz.
# Paths are relative to this file. Velocities NED in m/s, durations in s.
scenario:
  vehicle_id: kp2-1
  operator_id: scenario
  aircraft_port: 14580        # vehicle-sim's port; 0 = a free port chosen by the kernel, the gateway is told
  services:
    vehicle_sim: ../vehicle-sim.yaml
    aerodb_service: ../aerodb-service.yaml
    flight_dynamics: ../flight-dynamics.yaml
    d2p_gateway: ../d2p-gateway.yaml
    recorder: ../recorder.yaml
  timing:
    health_timeout_s: 30      # every service RUNNING (first start loads the AeroDB)
    engage_timeout_s: 20      # pre-stream 1 s + Offboard + arm, with retries
    stop_timeout_s: 10        # each part after SIGTERM
    command_resend_s: 1.0     # a velocity command is repeated like an operator's held stick
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 15}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 8}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 8}
    - {name: south, kind: velocity, velocity_ned_mps: [-3, 0, 0], duration_s: 8}
    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 8}
    - {name: hold, kind: hold, duration_s: 4}
    - {name: land, kind: land, duration_s: 20}
