# Fault: the gateway dies mid-flight (docs/SCENARIO.md, "Faults"). After take-off and a northbound leg,
# d2p-gateway is killed with SIGKILL, as a crash or a power cut of the machine next to the radio would. Nobody
# tells the aircraft: it must leave Offboard on its own (COM_OF_LOSS_T after the last setpoint it got, within
# COM_OF_LOSS_T plus timing.fault_margin_s of the kill) and nothing may reach it afterwards. A new gateway is
# started 2 s later; it must hear the aircraft and then leave it alone until the operator's ENGAGE, which
# re-anchors the twin to where the aircraft held. Then west and land.
#   build/bin/vdt-scenario --config config/scenarios/gateway-crash.yaml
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
    - {name: gateway-dies, kind: kill_gateway, restart: true, duration_s: 2}
    - {name: re-engage, kind: engage, duration_s: 20}
    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 6}
    - {name: hold, kind: hold, duration_s: 3}
    - {name: land, kind: land, duration_s: 25}
