# mav_controller (vehicle host): pure pursuit + LQR on the learned model (seed Sec. V-A, V-C).
# Every key is optional; the values here are the defaults. Units in the names.
model: config/controller/model.yaml   # learned by: mav sysid --simulate-excitation --seed 1 --out ...
flight_log_csv: ""                    # e.g. /tmp/flight.csv: state, command, time per step (mav sysid, mav eval wind)
controller:
  q_diag: [2.0, 2.0, 4.0, 4.0, 2.0]   # LQR state weights over [x, y, vx, vy, yaw] (Eq. 10)
  r_diag: [40.0, 40.0, 1.0]           # input weights over [roll_w, pitch_w, yaw_rate]
  max_spectral_radius: 0.999          # refuse a closed loop A - BK with an eigenvalue modulus >= this
  lookahead_m: 1.0                    # pure-pursuit lookahead along the trajectory
  max_tilt_rad: 0.35                  # command saturation (about 20 degrees)
  max_tilt_rate_radps: 3.0            # tilt command rate limit
  max_yaw_rate_radps: 1.0
  climb_gain_per_s: 1.0               # height hold: climb rate = gain * (z_ref - z)
  max_climb_rate_mps: 1.0
  trajectory_timeout_s: 0.35          # failsafe: no valid trajectory this long -> brake, then hold position.
                                      # The planner sends one at least every 0.1 s (replan_period_s) while
                                      # its map is fresh, so this is the dead-link deadline (lossy-link issue)
  state_timeout_s: 0.25               # no fresh state this long -> level hover command
  brake_done_speed_mps: 0.15          # braking ends below this speed ...
  max_brake_s: 2.0                    # ... or after this long (a wind may never let the speed drop)
  end_decel_mps2: 1.0                 # slow down into the last point of a trajectory (v <= sqrt(2 a r))
  wind_correction: true               # feed the online wind bias (Eq. 9) forward
  wind:
    window_size: 20                   # N one-step errors the bias is averaged over
    variance_ratio_max: 4.0           # apply while the window variance <= this x the calm-air variance
    max_velocity_bias_mps: 0.5        # a larger mean is a fault (state jump), not wind
  trajectory:
    max_speed_mps: 3.0                # refuse a trajectory faster than this ...
    speed_tolerance: 0.2              # ... (fraction of slack)
    max_offset_m: 2.0                 # refuse a trajectory starting further than this from the vehicle
    max_height_offset_m: 2.0
    max_points: 1000
