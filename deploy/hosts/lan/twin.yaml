# The twin host of the example site (198.18.15.10 in config/dds/site.xml), simple discovery over unicast peers:
#   vdt-launch {share}/hosts/lan/twin.yaml [--state-dir DIR]
# {share} {etc} {state} are the installation's share/vdt, its etc/vdt and the state directory (docs/DEPLOYMENT.md).
launch:
  host: twin
  state_dir: /var/lib/vdt/twin         # logs/<service>.log, the recordings, the servers' files
  dds:
    profiles: "{share}/dds/site.xml"
    profile: vdt.lan
  restart: {initial_backoff_s: 1, max_backoff_s: 30, max_restarts: 10, stable_after_s: 60}
  services:
    - name: aerodb-service
      program: aerodb-service
      args: [--config, "{etc}/aerodb-service.yaml"]
    - name: flight-dynamics
      program: flight-dynamics
      args: [--config, "{etc}/flight-dynamics.yaml"]
      after: [aerodb-service]          # it takes its AeroDB from the bus once aerodb-service offers one
    - name: recorder
      program: recorder
      args: [--config, "{etc}/recorder.yaml", --output-dir, "{state}/recordings"]
