# Figure 9: the world of figures 6-8 with measurement noise on the wheel speeds and a torque
# disturbance, seeded so the run is reproducible.
name: fig9-noise
robot: ../../models/burger/burger.urdf
tau_max: 0.02               # N m per wheel: below where the burger's wheels start to slip on Bullet (~0.045 N m, weight shifts onto the caster)
duration: 3.0               # s (the paper plots 2 s)
dt: 0.001                   # s
reference: {v: 0.2, omega: 0.5}   # the leader's (m/s, rad/s)
controller: {law: timeopt, gain: 1.0, alpha_max: auto}
convergence: {tol: 0.02}
graph: {topology: custom, edges: [[0, 1], [0, 2], [1, 3], [2, 4], [3, 5], [4, 5], [1, 2]], pinned: [0]}
robots:                     # initial (v, omega) differ; all start heading +x
  - {x: 0.0,  y: 0.0,  v: 0.00, omega: 0.0}
  - {x: -0.5, y: 0.5,  v: 0.05, omega: 1.0}
  - {x: -0.5, y: -0.5, v: 0.10, omega: -1.0}
  - {x: -1.0, y: 1.0,  v: 0.15, omega: 0.5}
  - {x: -1.0, y: 0.0,  v: 0.22, omega: -0.5}
  - {x: -1.0, y: -1.0, v: 0.12, omega: 1.5}
noise: {seed: 9, speed_std: 0.02, torque_std: 0.0005}   # rad/s, N m
