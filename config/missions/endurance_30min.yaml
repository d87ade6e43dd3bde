# Issue 9's endurance flight: 30 minutes of the whole system (every component its own process,
# realtime) through the low-density forest stretched to 2.9 km, to show memory and queues stay
# bounded (the report's CPU and memory table and flight.log's [monitor] lines give the peak and
# the course of each component's RSS). At 1.5 m/s, 2600 m take ~29 minutes; the time limit ends
# it at 31 minutes whatever happens.
#   build/bin/mav fly --mission config/missions/endurance_30min.yaml --seed 7 --out DIR --json
world: config/world/forest_long.yaml
speed_mps: 1.5
goal_w_m: [2900.0, 0.0]
distance_m: 2600
time_limit_s: 1860
mode: multi
wind: true
