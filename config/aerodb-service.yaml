# aerodb-service: the aerodynamic databases on offer. Paths are relative to this file.
aerodb:
  databases:
    # The KP-2 AeroDB fused by EHK (deploy/train-aerodb.sh; report in data/aerodb/kp2-ehk-report/): the twins fly on it.
    - path: ../data/aerodb/kp2-ehk.json
      active: true
    # The handbook AeroDB, made at build time by kp2-aerodb-gen: on offer when this tree is built.
    - path: ../build/data/kp2_aerodb.json
      optional: true
  rescan_period_s: 2
