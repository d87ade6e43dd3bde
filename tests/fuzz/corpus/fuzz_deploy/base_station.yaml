# Base-station host: perception, mapping and planning: the direct VO on the video link, the
# multi-hypothesis mapper, the receding-horizon planner and the health monitor.
domain: 0
transport: shm
qos: config/qos/profiles.xml
vehicle: mav1
hosts:
  base_station:
    components:
      - name: direct_vo
        component: direct_vo
        config: config/direct_vo/direct_vo.yaml
        args: [--use-sim-time]   # simulated flight; drop for a real airframe
        restart: on-failure
        max_restarts: 5
      - name: mapper
        component: mapper
        config: config/mapper/mapper.yaml
        args: [--use-sim-time]
        restart: on-failure
        max_restarts: 5
      - name: planner
        component: planner
        config: config/planner/planner.yaml
        args: [--use-sim-time]
        restart: on-failure
        max_restarts: 5
      - name: monitor
        component: monitor
        config: config/monitor/base_station.yaml
        restart: on-failure
