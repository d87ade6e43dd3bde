# mav_viewer (base station): the live view. Foxglove connects to ws://<bind_address>:<websocket_port>
# (Foxglove: Open connection -> Foxglove WebSocket); a browser opens http://<bind_address>:<http_port>/.
# Every key is optional; the values here are the defaults. Units in the names.
# `--ws-port`, `--http-port` and `--bind-address` override the first three.
bind_address: 127.0.0.1        # loopback: this machine only; the base station's LAN address to share it
websocket_port: 8765           # Foxglove's default; 0: any free port (logged); -1: off
http_port: 8080                # the live page; 0: any free port (logged); -1: off
page_rate_hz: 15.0             # newest sample of each stream encoded at most this often; the page polls at it
max_client_buffer_kib: 4096    # a Foxglove client with more unsent than this skips frames until it drains
page_idle_s: 3.0               # no page request this long: stop encoding for the page
library: config/planner/library.txt   # the planner's library, drawn at the chosen trajectory's start ('' = chosen only)
qos_profile: video             # best effort, volatile, depth 1: never holds back a writer of the pipeline
png_compression: 1             # zlib level of the depth and map PNGs
stale_after_s: 2.0             # a stream silent this long shows 0 Hz
depth_colours: {near_m: 0.5, far_m: 20.0}   # inverted jet: red at near_m, blue at far_m
map:
  size_px: 360                 # the page's map image
  span_m: 30.0                 # world distance across it, centred on the vehicle
  grid_m: 5.0
  max_path_points: 20000
  path_step_m: 0.05
