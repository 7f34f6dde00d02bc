# The KP-2 AeroDB from one source alone (kriging on the viscous-lattice dataset), for the mission comparison
# (deploy/mission-comparison.sh). Paths are relative to this file.
training:
  database: {id: kp2-viscous-lattice-kriging, version: 1.0.0}
  base: ../../build/data/kp2_aerodb.json
  output: ../../runs/aerodb/kp2-viscous-lattice-kriging.json
  report_dir: ../../runs/aerodb/kp2-viscous-lattice-kriging-report
  method: kriging
  datasets:
    - {name: viscous-lattice, file: ../../data/aero/viscous-lattice/kp2-viscous-lattice.csv, exclude: [unconverged], max_samples: 150}
  groups:
    - {term: "0", coefficients: [CL, CD, Cm, CY, Cl, Cn], high: viscous-lattice}
    - {term: q, coefficients: [CL, CD, Cm], high: viscous-lattice}
    - {term: p, coefficients: [CY, Cl, Cn], high: viscous-lattice}
    - {term: r, coefficients: [CY, Cl, Cn], high: viscous-lattice}
    - {term: de, coefficients: [CL, CD, Cm], high: viscous-lattice}
    - {term: da, coefficients: [CY, Cl, Cn], high: viscous-lattice}
    - {term: dr, coefficients: [CY, Cl, Cn], high: viscous-lattice}
  domain: {alpha_deg: [-20, 30], beta_max_deg: 20, blend_deg: 5}
  kriging: {kernel: gaussian, theta_bounds: [1.0e-3, 1.0e+2], starts: 4, threads: 2, nugget: 1.0e-8}
