# mav_direct_vo (base station): semi-dense direct VO (seed Sec. IV) on the front camera's video
# link. The intrinsics and distortion come from the front camera's camera_info; the mount
# T_body_cam must match the sensors config (config/sensors/sim.yaml: 8 cm ahead, 2 cm up, level).
input: compressed               # compressed (the JPEG video link) or raw
depth_rate_hz: 10               # keyframe depth + variance for the mapper (2 of 3 frames), and on every new keyframe: at 15 Hz the mapper and planner load raised camera -> command p95 from 86 to 105-109 ms (docs/results.md)
input_wait_ms: 100              # a frame waits this long at most for the gyro and vehicle state of its stamp
vo:
  T_body_cam: {xyz_m: [0.08, 0.0, 0.02]}
  use_imu_prior: true           # gyro preintegration as the rotation of the tracking guess (Eq. 3-6)
  imu_rotation_prior_sigma_rad: 3.0e-4   # gyro also as a rotation prior (RotationPrior): closed loop (JPEG q80, gusts) the image-only rotation drifted ~1 deg/s in pitch and lost tracking
