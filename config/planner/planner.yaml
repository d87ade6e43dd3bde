# mav_planner (base station): receding horizon over the maximum-dispersion library (Sec. V-A).
# Every key is optional; the values here are the defaults unless noted. Units in the names.
# `--mode single|reactive|oracle` overrides `mode` for the Fig. 9 baselines.
library: config/planner/library.txt    # mav planner library --out config/planner/library.txt --png docs/img/library.png
mode: multi                    # multi (3 hypotheses) | single (mean map) | reactive | oracle
goal_w_m: [420.0, 0.0]         # beyond the simulated forest (x 0..400 m)
goal_tolerance_m: 2.0
height_w_m: 1.5                # flight height, world frame (the simulator starts 1.5 m above the ground)
max_map_age_s: 1.0             # an obstacle map this much older than the newest state is stale
state_timeout_s: 0.5           # no fresh state: no plan (the controller brakes on its own timeout)
heading_from_velocity_above_mps: 0.5
replan_period_s: 0.1           # no new map this long: plan again on the last one (0: on maps only) ...
max_map_travel_m: 3.0          # ... until the vehicle moved this far from where it was made ...
max_last_map_age_s: 10.0       # ... or it is this old
takeoff:                       # the first plans slowly: the VO sees depth only once the vehicle moves
  start_speed_mps: 0.75
  ramp_s: 8.0                  # then linearly up to planner.speed_mps
planner:
  vehicle_radius_m: 0.35       # the simulated airframe is 0.25 m; 0.1 m for a voxel centre's offset
  safety_margin_m: 0.30
  collision_horizon_m: 5.0
  weight_proximity: 2.0
  weight_goal_per_m: 1.0
  weight_heading_per_rad: 0.5
  weight_smoothness_per_m: 0.3
  max_collision_probability: 0.5
  speed_mps: 1.5
  field_of_view_half_rad: 0.6  # the front camera sees +-38.7 deg (640 px, fx 400): only seen space is free
  seen_radius_m: 1.0
  weight_collision: 0.0        # 0: lowest P_collision first, cost among equals (the paper); > 0: P as a cost
  grid: {half_extent_m: 6.0, clearance_cap_m: 1.0, max_cell_m: 0.1}
