# The twin host of the example site with DDS Security (docs/DEPLOYMENT.md, "PKI"): every participant has its
# own certificate and permissions (made by share/vdt/pki/make-pki.sh --transport site into {etc}/pki), so
# each service runs with its own profile vdt.secure.<service>.<host>. Simple discovery over unicast peers: the
# Discovery Server cannot be combined with security in Fast DDS 2.9.1.
launch:
  host: twin
  state_dir: /var/lib/vdt/twin
  dds:
    profiles: "{etc}/pki/secure_profiles.xml"
    profile: vdt.secure.vdt-launch.twin
  services:
    - name: aerodb-service
      program: aerodb-service
      args: [--config, "{etc}/aerodb-service.yaml"]
      environment: {VDT_DDS_PROFILE: vdt.secure.aerodb-service.twin}
    - name: flight-dynamics
      program: flight-dynamics
      args: [--config, "{etc}/flight-dynamics.yaml"]
      after: [aerodb-service]
      environment: {VDT_DDS_PROFILE: vdt.secure.flight-dynamics.twin}
    - name: recorder
      program: recorder
      args: [--config, "{etc}/recorder.yaml", --output-dir, "{state}/recordings"]
      environment: {VDT_DDS_PROFILE: vdt.secure.recorder.twin}
