# values that are flow maps and lists
world: ../../worlds/six_robots.yaml
axes:
  reference: [{v: 0.1, omega: 0.0}, {v: 0.3, omega: -0.5}]
  graph: [{topology: ring, pinned: [0]}, {topology: complete, pinned: [0, 1]}]
  controller: [{law: consensus, gain: 2.0}, {law: timeopt, gain: 1.0, alpha_max: auto}]
  duration: [0.02]
