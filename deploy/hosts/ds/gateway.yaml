# The gateway host of the example site (198.18.15.20): the D2P gateway, and behind it the aircraft. Here the
# aircraft is vehicle-sim on this host's loopback (MAVLink UDP 127.0.0.1:14580); with a real aircraft remove
# vehicle-sim and set the aircraft's address in d2p-gateway.yaml (allow_remote: true).
launch:
  host: gateway
  state_dir: /var/lib/vdt/gateway
  dds:
    profiles: "{share}/dds/site.xml"
    profile: vdt.ds.client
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
