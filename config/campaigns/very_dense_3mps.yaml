# Fig. 9 on a harder task than the paper's (config/missions/very_high_density_3mps.yaml: 1 tree
# per 4 x 4 m^2 at 3 m/s), where the paper's conditions (1.5 m/s, 1 tree per 6 x 6 or 12 x 12 m^2)
# separated no mode: every cell flew 1050 m without the pilot. Seeds 101-103 (not used while
# tuning), one 350 m crossing each: >= 1 km per cell. The oracle is the flight system with
# perfect depth: the true depth, its near and far maps at z/(1 +- 0.05), scored as multi scores.
#   build/bin/mav eval flight --campaign config/campaigns/very_dense_3mps.yaml --out DIR [--resume]
densities:
  very_high: config/missions/very_high_density_3mps.yaml
modes: [multi, single, reactive, oracle]
seeds: [101, 102, 103]
distance_per_flight_m: 350
min_distance_per_cell_m: 1000
timing: lockstep
