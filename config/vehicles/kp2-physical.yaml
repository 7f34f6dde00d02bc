# The "real aircraft" for vehicle-sim: the KP-2 as weighed and flown, deliberately not the twin's nominal
# parameter set (config/vehicles/kp2.yaml), so a twin and a bridge are tested against an aircraft they do not
# know exactly. Read by vdt::vehicle::load_kp2_parameters: only the differences are listed, unknown keys are
# rejected. The offsets are plausible build/measurement differences, not published figures.
metadata:
  vehicle: KP-2 physical stand-in for vehicle-sim
  sources: kp2.yaml plus assumed offsets (payload/wiring +3 % mass, CG 1 cm aft, inertia +5 %, aero -4 % lift, +8 % drag)

mass:
  mass_kg: 12.18                  # +3 % over the 11.828 kg MTOW of the twin
  inertia_kgm2: {ixx: 0.8207, iyy: 2.177, izz: 1.494, ixy: 0.0, ixz: -0.1642, iyz: 0.0}
  product_convention: integral
  cg_offset_m: [-0.01, 0.0, 0.005]   # 1 cm aft, 5 mm low of the design CG

aero:
  scale: {CL: 0.96, CD: 1.08, CY: 1.0, Cl: 0.97, Cm: 1.03, Cn: 1.0}

actuators:
  motor_time_constant_s: 0.06     # slower spin-up than the twin's 0.05 s
