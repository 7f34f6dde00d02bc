# A fleet flown at once (docs/SCENARIO.md, "Fleets"): one vehicle-sim with N aircraft (instance i on port
# 14580 + i, MAV_SYS_ID 1 + i, PX4 multi-vehicle SITL's offsets), one flight-dynamics with N twins, one
# d2p-gateway streaming them all at 30 Hz, the recorder. Vehicle i (kp2-1 .. kp2-N) starts 30 m east of the
# one before, twin and aircraft alike, and flies the seed's square from there: N squares side by side. The
# report (scenario_summary.md) has a row per vehicle and the fleet's worst case.
#   build/bin/vdt-scenario --config config/scenarios/fleet.yaml              # 4 vehicles
#   build/bin/vdt-scenario --config config/scenarios/fleet.yaml --fleet 20   # 20 (ports 14580..14599)
# Paths are relative to this file. Velocities NED in m/s, durations in s.
scenario:
  vehicle_id: kp2-1           # the first of the fleet (the fleet's ids are id_prefix + 1..count)
  operator_id: scenario
  aircraft_port: 14580        # instance 0's port, the others follow; 0 = each a free port (logged, the gateway is told)
  services:
    vehicle_sim: ../vehicle-sim.yaml
    aerodb_service: ../aerodb-service.yaml
    flight_dynamics: ../flight-dynamics.yaml   # its first vehicle is copied for every twin
    d2p_gateway: ../d2p-gateway.yaml           # its first aircraft is copied for every vehicle
    recorder: ../recorder.yaml
    # vr_renderer: ../vr-renderer.yaml         # the view attached to kp2-1: a few frames in RUN/frames
  renderer:
    save_max: 5
  fleet:
    count: 4
    id_prefix: kp2-
    spacing_ned_m: [0, 30, 0]   # the square is 24 m a side: 30 m apart never overlap
    report_plots_max: 4         # vdt report plots for the first 4 vehicles (and any hit by a fault)
  timing:
    health_timeout_s: 60      # 20 twins and aircraft take longer to come up
    engage_timeout_s: 40
    stop_timeout_s: 15
    command_resend_s: 1.0
  steps:
    - {name: takeoff, kind: takeoff, altitude_m: 5, duration_s: 20}
    - {name: north, kind: velocity, velocity_ned_mps: [3, 0, 0], duration_s: 8}
    - {name: east, kind: velocity, velocity_ned_mps: [0, 3, 0], duration_s: 8}
    - {name: south, kind: velocity, velocity_ned_mps: [-3, 0, 0], duration_s: 8}
    - {name: west, kind: velocity, velocity_ned_mps: [0, -3, 0], duration_s: 8}
    - {name: hold, kind: hold, duration_s: 4}
    - {name: land, kind: land, duration_s: 30}
