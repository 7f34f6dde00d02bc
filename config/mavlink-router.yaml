# mavlink-router: MAVLink between UDP endpoints (see docs/MAVLINK_ROUTER.md). Every key is checked at start;
# an unknown key, a bad port or an address outside 127.0.0.0/8 without `allow_remote: true` stops the start
# with file, line, key and reason (exit 78).
mavlink_router:
  stats_period_s: 10        # one stats line per endpoint this often; 0 = only at exit
  endpoints:
    # The vehicle: PX4 SITL's offboard/API link (or the vdt vehicle simulator) sends from 14580 to 14540.
    # Server mode locks onto the first sender and replies there.
    - name: vehicle
      mode: server
      address: 127.0.0.1
      port: 14540
      peer_timeout_s: 5     # a silent peer may be replaced by the next sender after this long
    # The offboard bridge (or MAVSDK with udpout://127.0.0.1:14541) connects here.
    - name: offboard
      mode: server
      address: 127.0.0.1
      port: 14541
      peer_timeout_s: 5
    # QGroundControl listens on 14550 by default: it attaches and watches without configuration.
    - name: gcs
      mode: client
      address: 127.0.0.1
      port: 14550
      # allow_msg_ids: [0, 30, 32, 33]   # or block_msg_ids: [...]; one of the two, filters what is sent here
