# The twin host of the example site (198.18.15.10 in config/dds/site.xml), discovery through the Discovery Server:
#   vdt-launch {share}/hosts/ds/twin.yaml [--state-dir DIR]
# {share} {etc} {state} are the installation's share/vdt, its etc/vdt and the state directory (docs/DEPLOYMENT.md).
launch:
  host: twin
  state_dir: /var/lib/vdt/twin         # logs/<service>.log, the recordings, the servers' files
  dds:
    profiles: "{share}/dds/site.xml"
    profile: vdt.ds.client
  restart: {initial_backoff_s: 1, max_backoff_s: 30, max_restarts: 10, stable_after_s: 60}
  services:
    - name: discovery-server
      program: fast-discovery-server   # Debian fastdds-tools; server 0 of config/dds/site.xml
      args: [-x, "vdt.ds.server0@{share}/dds/site.xml"]
      ready: started                   # it publishes no ServiceHealth
      ready_delay_s: 1
      stop_signal: INT                 # 2.9.1 shuts down cleanly only on SIGINT
    - name: aerodb-service
      program: aerodb-service
      args: [--config, "{etc}/aerodb-service.yaml"]
      after: [discovery-server]
    - name: flight-dynamics
      program: flight-dynamics
      args: [--config, "{etc}/flight-dynamics.yaml"]
      after: [aerodb-service]          # it takes its AeroDB from the bus once aerodb-service offers one
    - name: recorder
      program: recorder
      args: [--config, "{etc}/recorder.yaml", --output-dir, "{state}/recordings"]
      environment: {VDT_DDS_PROFILE: vdt.ds.observer}   # records every topic: sees every endpoint
