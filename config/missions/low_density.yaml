# The paper's low-density condition (1 tree per 12 x 12 m^2, Sec. VI-C) at 1.5 m/s with gusty
# wind, across the whole forest toward a goal beyond it.
world: config/world/forest_low.yaml
speed_mps: 1.5
goal_w_m: [420.0, 0.0]
distance_m: 350
mode: multi
wind: true
