# mav_mapper (base station): three OctoMaps, one per depth hypothesis (seed Sec. IV-C).
# Every key is optional; the values here are the defaults. Units in the names.
# `--mode reactive` (memory false) and `--mode oracle` (input truth, pixel_stride 4) override
# these for the Fig. 9 baselines; `--save DIR` writes mean.bt near.bt far.bt when stopping.
input: vo                      # vo: the direct VO's depth at the vehicle's state | truth: the simulator's (oracle)
truth_relative_depth_sigma: 0.05  # truth input: near map at z/(1+s), far at z/(1-s) — the VO's typical margin around a perfect mean (0 = maps coincide)
T_body_cam: {xyz_m: [0.08, 0.0, 0.02]}   # front camera mount (config/sensors/sim.yaml), optical axes forward
max_depth_age_s: 2.0           # a depth map this much older than the newest state is stale: dropped
pose_tolerance_s: 0.1          # pose lookup at the keyframe's stamp may be this far outside the history
obstacles_half_xy_m: 7.0       # occupied voxels in this box around the vehicle go to the planner (map/obstacles)
obstacles_half_z_m: 2.0
octomap_rate_hz: 1.0           # the three binary trees for viewers (map/octomap)
crop_period_s: 1.0             # drop voxels outside the local window this often
save_dir: ""
mapper:
  resolution_m: 0.2
  prob_hit: 0.7
  prob_miss: 0.4
  clamping_min: 0.1192
  clamping_max: 0.971
  max_range_m: 10.0
  min_range_m: 0.3
  pixel_stride: 1
  min_point_height_w_m: 0.6    # ground rolls +-0.3 m in the simulated forest: lower endpoints are ground
  min_hit_support_fraction: 0.01  # a hit needs this share of the pixels a voxel spans at its range (near outliers)
  window_half_xy_m: 15.0
  window_half_z_m: 5.0
  memory: true
