# monitor for the simulated system: every host's components are expected.
report_period_s: 2.0
stale_after_s: 3.0
expect_components: [sim, sensors, state_estimator, controller, direct_vo, mapper, planner]
watch_sensors: true
