# vr-renderer: the twin and the aircraft in 3D (docs/VR_CONSOLE.md). Every key is checked at start; an unknown key
# or a value out of range stops it with file, line, key and reason. SI units; angles in degrees here.
vr_renderer:
  vehicle_id: kp2-1
  geometry_file: vehicles/kp2-geometry.yaml   # the KP-2's shape (relative to this file)
  egl_platform: auto        # auto: a GPU EGL device if there is one, else Mesa surfaceless (llvmpipe) | device | surfaceless
  rate_hz: 30
  frame_trigger: twin_arrival   # twin_arrival: a due frame is drawn as soon as a fresh twin state arrives | timer
  arrival_grace_ms: 15      # twin_arrival: without a fresh state by due + this, the timer draws the frame
  overlap_stages: true      # draw frame k+1 while frame k gets its HUD and JPEG on a second thread
  max_head_pose_rate_hz: 150   # headset poses a page may send per second (more are refused)
  viewpoint: chase          # chase | cockpit | ground | top (the page switches it live)
  stereo: false             # true: two eyes side by side, eye_width x eye_height each
  width: 1280
  height: 720
  eye_width: 960
  eye_height: 1080
  ipd_m: 0.063
  convergence_m: 10.0       # distance of the zero-parallax plane of the asymmetric frustums
  vertical_fov_deg: 60
  lens_warp:                # pre-warp for a phone-in-viewer headset (Cardboard v1 coefficients)
    enabled: false
    k1: 0.441
    k2: 0.156
    half_fov_deg: 40
  hud: true
  jpeg_quality: 80          # 50..100: the frame code survives from 50 up
  stale_after_s: 0.5        # the HUD shows TWIN STALE past this
  bind_address: 127.0.0.1   # anything else needs allow_remote: true
  port: 8090
  route_ned_m: [[0, 0, -10], [20, 0, -10], [20, 20, -10], [0, 20, -10]]   # the square (config/scenarios/square.yaml)
  world:
    terrain_half_size_m: 300
    hill_height_m: 12
    flat_radius_m: 60
    vertiport_size_m: 12
    buildings:
      - {north_m: -20, east_m: 60, size_north_m: 14, size_east_m: 10, height_m: 18}
      - {north_m: 10, east_m: 75, size_north_m: 12, size_east_m: 12, height_m: 30}
      - {north_m: 40, east_m: 65, size_north_m: 10, size_east_m: 16, height_m: 12}
      - {north_m: 80, east_m: -10, size_north_m: 20, size_east_m: 40, height_m: 9}
      - {north_m: -70, east_m: -50, size_north_m: 16, size_east_m: 16, height_m: 24}
      - {north_m: -40, east_m: 110, size_north_m: 20, size_east_m: 14, height_m: 45}
