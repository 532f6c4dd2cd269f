# The sweep page's test: two torque limits on the six-robot world, short runs.
name: view-tiny
world: ../../worlds/six_robots.yaml
axes:
  tau_max: [0.02, 0.05]
  duration: [0.3]
