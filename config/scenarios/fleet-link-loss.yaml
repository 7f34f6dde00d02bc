# A fault in one vehicle of a fleet (docs/SCENARIO.md, "Fleets"): four vehicles take off and fly north; then
# kp2-2's radio link drops for 3 s (its own relay, between the gateway and its aircraft). kp2-2 must fail safe
# on its own (COM_OF_LOSS_T, COM_OBL_RC_ACT) and the gateway must see its link go and come back, exactly as in
# link-loss.yaml; every other vehicle must fly on undisturbed (still engaged, link up, 30 Hz every second).
# Then kp2-2 alone is engaged again, and all four fly east, hold and land.
#   build/bin/vdt-scenario --config config/scenarios/fleet-link-loss.yaml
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
  fleet:
    count: 4
    id_prefix: kp2-
    spacing_ned_m: [0, 30, 0]
  timing:
    health_timeout_s: 60
    engage_timeout_s: 40
    stop_timeout_s: 15
    command_resend_s: 1.0
    fault_margin_s: 0.5
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 20}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 5}
    - {name: radio-drop, kind: link_outage, vehicle: 2, duration_s: 3}
    - {name: re-engage, kind: engage, vehicle: 2, duration_s: 20}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 5}
    - {name: hold, kind: hold, duration_s: 3}
    - {name: land, kind: land, duration_s: 30}
