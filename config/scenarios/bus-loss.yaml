# Fault: the bus between the ground services turns lossy in flight (docs/SCENARIO.md, "Faults"). After take-off
# and a northbound leg, 20 % of the DDS packets of the scenario's domain are dropped as they arrive on this
# host (iptables on loopback, RTPS packets on the domain's ports only: needs root) for 5 s: the twin, the
# gateway, the recorder and the scenario's observer all lose packets at once. The reliable streams repair the
# losses well inside the gateway's stale threshold, so the loop must ride it out (still Offboard, still
# engaged), no setpoint may carry a state older than the threshold, and the twin must reach full rate again
# once the bus is clear. Then it flies east, holds and lands.
#   sudo build/bin/vdt-scenario --config config/scenarios/bus-loss.yaml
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
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 5}
    - {name: lossy-bus, kind: bus_loss, loss_ratio: 0.2, duration_s: 5}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 5}
    - {name: hold, kind: hold, duration_s: 3}
    - {name: land, kind: land, duration_s: 25}
