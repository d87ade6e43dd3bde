out: flights/flight.mcap
topics: [rt/mav1/state, rt/mav1/imu]
compression: zstd
flush_period_s: 1.0
max_queue_mib: 256
