# A few minutes' campaign to check the machinery (not a figure): high density, multi vs reactive,
# 2 seeds x 40 m.
#   build/bin/mav eval flight --campaign config/campaigns/smoke.yaml --out /tmp/smoke
densities:
  high: config/missions/high_density.yaml
modes: [multi, reactive]
seeds: [201, 202]
distance_per_flight_m: 40
min_distance_per_cell_m: 80
timing: lockstep             # the same flights however loaded the machine is (realtime: paced by the wall clock)
