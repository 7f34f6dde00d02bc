# The KP-2 AeroDB from one source alone (kriging on the cfd dataset), for the mission comparison
# (deploy/mission-comparison.sh). Paths are relative to this file.
# CFD has no rate or control runs: those tables stay the base's (the handbook).
training:
  database: {id: kp2-cfd-kriging, version: 1.0.0}
  base: ../../build/data/kp2_aerodb.json
  output: ../../runs/aerodb/kp2-cfd-kriging.json
  report_dir: ../../runs/aerodb/kp2-cfd-kriging-report
  method: kriging
  datasets:
    - {name: cfd, file: ../../data/aero/cfd/kp2-cfd.csv, exclude: [unconverged]}
  groups:
    - {term: "0", coefficients: [CL, CD, Cm, CY, Cl, Cn], high: cfd}
  domain: {alpha_deg: [-20, 30], beta_max_deg: 20, blend_deg: 5}
  kriging: {kernel: gaussian, theta_bounds: [1.0e-3, 1.0e+2], starts: 4, threads: 2, nugget: 1.0e-8}
