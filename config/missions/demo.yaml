# A short demonstration flight (the README's first command): the whole system, every component
# its own process, through the low-density forest toward a goal beyond it. `mav fly --mission
# config/missions/demo.yaml [--mode multi|single|reactive|oracle] [--seed N] [--distance M]`.
world: config/world/forest_low.yaml
speed_mps: 1.5
goal_w_m: [420.0, 0.0]
distance_m: 60
mode: multi
wind: true
