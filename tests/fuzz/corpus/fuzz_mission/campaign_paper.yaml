# The seed's Fig. 9 (Sec. VI-C): distance flown autonomously per safety-pilot intervention, in
# low and high tree density, for the multi-hypothesis planner and the three baselines, at the
# paper's 1.5 m/s. One flight per seed per cell, each a crossing of the 420 m forest; these seeds
# were not used while tuning (tuning used 1-20). 3 x 350 m >= 1 km per cell.
#   build/bin/mav eval flight --campaign config/campaigns/paper.yaml --out eval_flight [--resume]
densities:
  low: config/missions/low_density.yaml
  high: config/missions/high_density.yaml
modes: [multi, single, reactive, oracle]
seeds: [101, 102, 103]
distance_per_flight_m: 350
min_distance_per_cell_m: 1000
timing: lockstep             # the same flights however loaded the machine is (realtime: paced by the wall clock)
