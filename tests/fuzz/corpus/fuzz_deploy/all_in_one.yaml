# Every host of the simulated system on this machine, over shared memory:
#   sim host (airframe + world) -> vehicle host (sensor models, state estimator, controller)
#   -> base station (direct VO, mapper, planner, monitor): the vehicle flies toward the planner's
#   goal through the forest. The vehicle and base-station components follow the simulator's clock.
# mav launch deploy/all_in_one.yaml [--host sim --host vehicle] [--transport udp] [--duration 20]
domain: 0
transport: shm
qos: config/qos/profiles.xml
vehicle: mav1
hosts:
  sim:
    components:
      - name: sim
        component: sim
        config: config/sim/sim.yaml
        restart: never
  vehicle:
    components:
      - name: sensors
        component: sensors
        config: config/sensors/sim.yaml
        restart: on-failure
        max_restarts: 5
      - name: state_estimator
        component: state_estimator
        config: config/state_estimator/sim.yaml
        args: [--use-sim-time]
        restart: on-failure
        max_restarts: 5
      - name: controller
        component: controller
        config: config/controller/controller.yaml
        args: [--use-sim-time]
        restart: on-failure
        max_restarts: 5
  base_station:
    components:
      - name: direct_vo
        component: direct_vo
        config: config/direct_vo/direct_vo.yaml
        args: [--use-sim-time]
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
        config: config/monitor/system.yaml
        restart: on-failure
