# The gateway host of the example site with DDS Security (see twin.yaml).
launch:
  host: gateway
  state_dir: /var/lib/vdt/gateway
  dds:
    profiles: "{etc}/pki/secure_profiles.xml"
    profile: vdt.secure.vdt-launch.gateway
  services:
    - name: vehicle-sim
      program: vehicle-sim
      args: [--config, "{etc}/vehicle-sim.yaml"]
      ready: started                   # it speaks only MAVLink: no ServiceHealth on the bus
      ready_delay_s: 1
    - name: d2p-gateway
      program: d2p-gateway
      args: [--config, "{etc}/d2p-gateway.yaml"]
      after: [vehicle-sim]
      environment: {VDT_DDS_PROFILE: vdt.secure.d2p-gateway.gateway}
