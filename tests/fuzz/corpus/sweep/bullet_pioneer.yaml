name: pioneer-relay
world: ../../worlds/pioneer_slip.yaml
axes:
  tau_max: [1.0, 9.0]
  controller.law: [timeopt, relay]
  convergence.tol: [0.02, 0.05]
  duration: [0.05]
seeds: [1, 2, 3]
