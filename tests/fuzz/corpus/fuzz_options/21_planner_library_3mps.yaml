# Library options for 3 m/s (the issue's fast condition): `mav planner library --options
# config/planner/library_3mps.yaml --out config/planner/library_3mps.txt --png docs/img/planner_library_3mps.png`.
# At 3 m/s a 15 deg bank allows kappa <= g tan(15 deg) / v^2 = 0.29 /m; the yaw rate 0.9 rad/s gives
# 0.30 /m: the bank limits. 7 m of arc is 2.3 s ahead (5 m would be 1.7 s, barely the braking
# distance of ~2 m plus the pipeline's ~0.1 s latency); 7 m is what the mapper's obstacle box
# (obstacles_half_xy_m 7 m) holds ahead.
speed_mps: 3.0
max_yaw_rate_radps: 0.9
length_m: 7.0
spacing_m: 0.25
