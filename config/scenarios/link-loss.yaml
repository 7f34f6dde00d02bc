# Fault: a poor radio, then the link drops in flight and comes back (docs/SCENARIO.md, "Faults"). After
# take-off and a northbound leg, the relay between gateway and aircraft first loses 20 % of the datagrams each
# way, in bursts of 3 on average (a fading radio, not independent drops), and delays the rest by 50 ms plus up
# to 100 ms of jitter (so they arrive out of order) for 5 s (the loop must ride it out: still Offboard, still
# engaged), then
# loses every datagram both ways for 3 s. The aircraft
# must leave Offboard on its own (COM_OF_LOSS_T, COM_OBL_RC_ACT) within COM_OF_LOSS_T plus
# timing.fault_margin_s; the gateway must see the link go down, stop streaming, and see it come back. The
# operator then re-engages (the twin is re-anchored to where the aircraft held), flies west and lands.
#   build/bin/vdt-scenario --config config/scenarios/link-loss.yaml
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
    - {name: poor-radio, kind: link_degrade, loss_ratio: 0.2, burst_length: 3, delay_s: 0.05, jitter_s: 0.1, duration_s: 5}
    - {name: radio-drop, kind: link_outage, duration_s: 3}
    - {name: re-engage, kind: engage, duration_s: 20}
    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 6}
    - {name: hold, kind: hold, duration_s: 3}
    - {name: land, kind: land, duration_s: 25}
