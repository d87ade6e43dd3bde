# Vehicle host: the components that fly on the airframe. In a simulated flight the sensors
# component runs its simulator backend (sensor models on the sim host's truth) and every
# component follows the simulator's clock (--use-sim-time); on a real airframe the sensors run
# the drivers and the clock is the wall clock (drop the args).
domain: 0
transport: shm            # on one machine; a real vehicle uses `profile` with the wireless profile
qos: config/qos/profiles.xml
vehicle: mav1
hosts:
  vehicle:
    components:
      - name: sensors
        component: sensors
        config: config/sensors/sim.yaml
        restart: on-failure
        max_restarts: 5
        backoff_s: 0.1
      - name: state_estimator
        component: state_estimator
        config: config/state_estimator/sim.yaml
        args: [--use-sim-time]
        restart: on-failure
        max_restarts: 5
        backoff_s: 0.1
      - name: controller
        component: controller
        config: config/controller/controller.yaml
        args: [--use-sim-time]
        restart: on-failure
        max_restarts: 5
        backoff_s: 0.1
