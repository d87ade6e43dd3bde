# The paper's high-density condition (1 tree per 6 x 6 m^2, Sec. VI-C) at 1.5 m/s with gusty wind.
world: config/world/forest_high.yaml
speed_mps: 1.5
goal_w_m: [420.0, 0.0]
distance_m: 200
mode: multi
wind: true
