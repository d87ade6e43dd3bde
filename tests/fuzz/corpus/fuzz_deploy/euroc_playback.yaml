# Dataset playback: the vehicle's sensors replaced by an EuRoC ASL recording (the synthetic one
# deploy/setup.sh writes, or a real one: set `dataset` in config/sensors/euroc_synthetic.yaml or
# pass --dataset through `args`), with the base station's monitor.
domain: 0
transport: shm
qos: config/qos/profiles.xml
vehicle: mav1
hosts:
  vehicle:
    components:
      - name: sensors
        component: sensors
        config: config/sensors/euroc_synthetic.yaml
        restart: on-failure
        max_restarts: 5
  base_station:
    components:
      - name: monitor
        component: monitor
        config: config/monitor/base_station.yaml
        restart: on-failure
