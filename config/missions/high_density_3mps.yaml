# The paper's high-density forest (1 tree per 6 x 6 m^2) at twice its speed, 3 m/s, with gusty
# wind: the planner flies the library built for 3 m/s (config/planner/library_3mps.yaml).
world: config/world/forest_high.yaml
speed_mps: 3.0
planner_library: config/planner/library_3mps.txt
goal_w_m: [420.0, 0.0]
distance_m: 200
mode: multi
wind: true
