# aerodb-service: the aerodynamic databases on offer. Paths are relative to this file.
aerodb:
  databases:
    - path: ../build/data/kp2_aerodb.json   # made at build time by kp2-aerodb-gen
      active: true
  rescan_period_s: 2
