# The operator host of the example site (198.18.15.30): discovery server 1, a BACKUP (it keeps its state in
# the state directory and restarts from it). The operator's commands come from the console or from
#   VDT_DDS_PROFILES={share}/dds/site.xml VDT_DDS_PROFILE=vdt.ds.client vdt fly   (or vdt pub)
launch:
  host: operator
  state_dir: /var/lib/vdt/operator
  dds:
    profiles: "{share}/dds/site.xml"
    profile: vdt.ds.client
  services:
    - name: discovery-server-backup
      program: fast-discovery-server
      args: [-x, "vdt.ds.server1@{share}/dds/site.xml"]
      ready: started
      ready_delay_s: 1
      stop_signal: INT
