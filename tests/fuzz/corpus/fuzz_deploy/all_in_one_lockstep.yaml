# The whole simulated system in lockstep: the simulator advances a step only when every flight
# component finished its tick and nothing is in flight between them (mav_runtime/lockstep.hpp),
# so the same seeds give the same flight on any machine, however slow; latencies are in
# simulated time. The monitor watches from outside the loop. No component restarts: a restarted
# one starts its sample counts from zero and the simulator would wait for it for ever.
# mav launch deploy/all_in_one_lockstep.yaml [--duration 30]   (mav fly --lockstep for missions)
domain: 0
transport: shm
qos: config/qos/profiles.xml
vehicle: mav1
hosts:
  sim:
    components:
      - name: sim
        component: sim
        config: config/sim/sim_lockstep.yaml
        args: [--lockstep]
        restart: never
  vehicle:
    components:
      - name: sensors
        component: sensors
        config: config/sensors/sim.yaml
        args: [--lockstep]
        restart: never
      - name: state_estimator
        component: state_estimator
        config: config/state_estimator/sim.yaml
        args: [--lockstep]
        restart: never
      - name: controller
        component: controller
        config: config/controller/controller.yaml
        args: [--lockstep]
        restart: never
  base_station:
    components:
      - name: direct_vo
        component: direct_vo
        config: config/direct_vo/direct_vo.yaml
        args: [--lockstep]
        restart: never
      - name: mapper
        component: mapper
        config: config/mapper/mapper.yaml
        args: [--lockstep]
        restart: never
      - name: planner
        component: planner
        config: config/planner/planner.yaml
        args: [--lockstep]
        restart: never
      - name: monitor
        component: monitor
        config: config/monitor/system.yaml
        restart: on-failure
