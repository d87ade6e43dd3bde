# monitor: health of the system as its heartbeats tell it.
report_period_s: 2.0        # how often the health table is logged
stale_after_s: 3.0          # a component silent this long is reported STALE
expect_components: [sensors, state_estimator, controller, direct_vo, mapper, planner]
watch_sensors: true         # subscribe to the front camera and IMU and report their rates
