# A harder task than the paper's, to separate the Fig. 9 modes: 1 tree per 4 x 4 m^2 (the paper's
# dense forest: 1 per 6 x 6 m^2) at 3 m/s (twice its speed) with gusty wind; the planner flies the
# library built for 3 m/s (config/planner/library_3mps.yaml). At 1.5 m/s in this forest no mode
# needed the pilot (seed 104, 150 m, reactive and multi alike).
world: config/world/forest_very_high.yaml
speed_mps: 3.0
planner_library: config/planner/library_3mps.txt
goal_w_m: [420.0, 0.0]
distance_m: 350
mode: multi
wind: true
