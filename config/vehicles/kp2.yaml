# KP-2 vehicle parameters for vdt::vehicle::load_kp2_parameters (docs/VEHICLE_MODEL.md).
# Every key is optional: a missing key keeps the built-in KP-2 default, so a variant (e.g. the real aircraft
# after weighing and swinging) can be a second file that lists only what differs. Unknown keys are rejected.
# Angles in degrees (keys ending _deg, rates _deg_s), everything else SI.
metadata:
  vehicle: KP-2 scaled box-wing tilt-rotor eVTOL
  sources: seed paper (mass, inertia, wind-tunnel thrust); kp2.md (rotor positions, tilt rate); estimates elsewhere

mass:
  mass_kg: 11.828                 # seed paper MTOW
  inertia_kgm2: {ixx: 0.7816, iyy: 2.073, izz: 1.423, ixy: 0.0, ixz: -0.1564, iyz: 0.0}
  product_convention: integral    # Ixz = integral of x z dm (tensor element +0.1564), docs/DYNAMICS.md
  cg_offset_m: [0.0, 0.0, 0.0]    # actual CG relative to the design CG, body FRD

aero:
  scale: {CL: 1.0, CD: 1.0, CY: 1.0, Cl: 1.0, Cm: 1.0, Cn: 1.0}

actuators:
  tilt: {time_constant_s: 0.1, rate_limit_deg_s: 15.0, min_deg: 0.0, max_deg: 90.0}
  aileron_servo: {time_constant_s: 0.03, rate_limit_deg_s: 300.0, min_deg: -25.0, max_deg: 25.0}
  ruddervator_servo: {time_constant_s: 0.03, rate_limit_deg_s: 300.0, min_deg: -25.0, max_deg: 25.0}
  ruddervator_rudder_sign: "+1"   # upright V assumed
  motor_time_constant_s: 0.05

propulsion:
  motor_reference_voltage_v: 16.8   # thrust table assumed measured at 16.8 V (docs/PROPULSION.md)
  battery_cells_in_series: 4
  battery_packs_in_parallel: 2
  battery_pack_capacity_ah: 16.0
  auxiliary_power_w: 10.0
  rotor_inertia_kgm2: 4.2e-4
  # FR, RL, FL, RR hub positions relative to the design CG (public JSBSim-format model, unverified)
  rotor_positions_m: [[0.474, 0.45, -0.053], [-0.486, -0.45, -0.053], [0.474, -0.45, -0.053], [-0.486, 0.45, -0.053]]

gear:
  # Skid ends relative to the design CG: assumed (the KP-2 gear geometry is not published)
  points_m: [[0.35, -0.30, 0.20], [0.35, 0.30, 0.20], [-0.35, -0.30, 0.20], [-0.35, 0.30, 0.20]]
  static_deflection_m: 0.02
  mu_static: 0.8
  mu_kinetic: 0.6
