# sim: the simulated airframe and world (sim host).
world: config/world/forest_high.yaml
mode: realtime               # realtime (paced by the wall clock x real_time_factor) | lockstep
real_time_factor: 1.0
lockstep_components: []      # lockstep: instance names the simulator waits for at every step
duration_s: 0                # 0: run until stopped
simulation:
  physics_rate_hz: 1000      # rigid-body integration
  truth_rate_hz: 200         # ground truth and clock
  vehicle_radius_m: 0.25
  start_height_agl_m: 1.5
  wind:
    seed: 3
    mean_world_mps: [0.5, 0.3, 0.0]
    gusts: {enabled: true, rate_per_s: 0.1, amplitude_min_mps: 1.0, amplitude_max_mps: 3.0}
