# Sim host: the simulated airframe and world, standing in for the real vehicle.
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
        restart: never         # a restarted simulator would start a new flight
