# World: the low-density forest (1 tree per 12 x 12 m^2, VI-C) stretched to 2.9 km for the
# 30-minute endurance flight (config/missions/endurance_30min.yaml, issue 9: bounded memory).
# The simulator and the sensors' simulator backend load the same file, so both see one forest.
seed: 1
preset: low                  # high: 1/36 trees per m^2; low: 1/144
x_min_m: -20.0               # region (world frame: x forward, y left, z up)
x_max_m: 2850.0
y_min_m: -60.0
y_max_m: 60.0
radius_min_m: 0.1            # trunk radius range
radius_max_m: 0.5
height_min_m: 4.0
height_max_m: 15.0
lean_max_rad: 0.17           # up to ~10 degrees, on lean_fraction of the trees
lean_fraction: 0.3
ground_amplitude_m: 0.3      # gently rolling ground
ground_wavelength_m: 30.0
start_x_m: 0.0               # the vehicle starts here, with no tree within clear_radius_m
start_y_m: 0.0
clear_radius_m: 3.0
