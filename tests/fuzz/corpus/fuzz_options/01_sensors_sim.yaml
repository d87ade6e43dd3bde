# sensors, simulator backend: the vehicle's IMU, laser altimeter and cameras as models fed by
# the simulator's ground truth (vehicle host).
backend: sim
world: config/world/forest_high.yaml     # the same world file the simulator loads
jpeg_quality: 80                         # front camera also JPEG-compressed for the video link; 0: off
camera_frame_id: cam_front
imu_frame_id: imu
sim:
  front_camera:
    rate_hz: 15
    intrinsics: {width_px: 640, height_px: 480, fx_px: 400, fy_px: 400, cx_px: 319.5, cy_px: 239.5}
    T_body_cam: {xyz_m: [0.08, 0.0, 0.02]}
    exposure_wobble: 0.05
  down_camera:
    rate_hz: 50
    intrinsics: {width_px: 160, height_px: 120, fx_px: 100, fy_px: 100, cx_px: 79.5, cy_px: 59.5}
  imu:
    seed: 11
    rate_hz: 200
  range:
    seed: 12
    rate_hz: 20
  true_depth: true
