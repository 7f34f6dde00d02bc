# The KP-2 AeroDB by EHK (docs/SURROGATE_TRAINER.md): OpenFOAM CFD as the high-fidelity source of the base
# tables, the viscous lattice, the vortex lattice and the handbook as low-fidelity sources. CFD has no rate or
# control runs, so for those terms the viscous lattice is the highest fidelity available.
# Paths are relative to this file. Train: build/bin/surrogate-trainer --spec config/training/kp2-ehk.yaml
training:
  database: {id: kp2-ehk, version: 1.0.0}
  base: ../../build/data/kp2_aerodb.json      # the handbook AeroDB made at build time (override: --base)
  output: ../../data/aerodb/kp2-ehk.json
  report_dir: ../../data/aerodb/kp2-ehk-report
  method: ehk
  # Few CFD cases: per table, the LF sources whose EHK predicts the left-out CFD cases best.
  low_selection: leave_one_out
  datasets:
    # Every CFD case, also those flagged unconverged (alpha -10 and 20 deg: the coefficients still moved over the
    # last 100 iterations, by 0.3 % and 1.8 % in CL): too few cases are settled to leave them out (docs/CFD.md).
    - {name: cfd, file: ../../data/aero/cfd/kp2-cfd.csv}
    - {name: viscous-lattice, file: ../../data/aero/viscous-lattice/kp2-viscous-lattice.csv, exclude: [unconverged], max_samples: 150}
    - {name: vlm, file: ../../data/aero/vlm/kp2-vlm.csv, max_samples: 150}
    - {name: handbook, file: ../../data/aero/handbook/kp2-handbook.csv, max_samples: 150}
  groups:
    - {term: "0", coefficients: [CL, CD, Cm, CY, Cl, Cn], high: cfd, low: [viscous-lattice, vlm, handbook]}
    - {term: q, coefficients: [CL, CD, Cm], high: viscous-lattice, low: [vlm, handbook]}
    - {term: p, coefficients: [CY, Cl, Cn], high: viscous-lattice, low: [vlm, handbook]}
    - {term: r, coefficients: [CY, Cl, Cn], high: viscous-lattice, low: [vlm, handbook]}
    - {term: de, coefficients: [CL, CD, Cm], high: viscous-lattice, low: [vlm, handbook]}
    - {term: da, coefficients: [CY, Cl, Cn], high: viscous-lattice, low: [vlm, handbook]}
    - {term: dr, coefficients: [CY, Cl, Cn], high: viscous-lattice, low: [vlm, handbook]}
  domain: {alpha_deg: [-20, 30], beta_max_deg: 20, blend_deg: 5}
  kriging: {kernel: gaussian, theta_bounds: [1.0e-3, 1.0e+2], starts: 4, threads: 2, nugget: 1.0e-8}
  advice: {count: 4, candidates: 400, seed: 1, speed_mps: 25, mesh_level: medium}
