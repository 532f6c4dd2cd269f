# A small, fast world for the plot tests: three Burger-class robots, 0.4 s, every tick logged.
name: plot-three
robot: ../../../models/burger/burger.urdf
tau_max: 0.05          # N m per wheel
duration: 0.4          # s
dt: 0.001              # s
reference: {v: 0.2, omega: 0.5}
controller: {law: timeopt, gain: 1.0, alpha_max: auto}
graph: {topology: complete, pinned: [0]}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0, v: 0.00, omega: 0.0}
  - {x: -0.5, y: 0.5, yaw: 0.0, v: 0.05, omega: 1.0}
  - {x: -0.5, y: -0.5, yaw: 0.0, v: 0.10, omega: -1.0}
