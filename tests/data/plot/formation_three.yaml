# A small formation world for the plot tests: three burgers close into a wedge behind the first
# while it turns left (docs/ALGORITHM.md section 9); 6 s, every tick logged, settles inside the run.
name: plot-formation
robot: ../../../models/burger/burger.urdf
tau_max: 0.05          # N m per wheel
duration: 6.0          # s
dt: 0.001              # s
reference: {v: 0.2, omega: 0.3}
controller: {law: timeopt-local}
graph: {topology: complete, pinned: [0]}
formation:
  shape: {kind: wedge, spacing: 0.35}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0}
  - {x: -0.4, y: 0.1, yaw: 0.2}
  - {x: -0.1, y: -0.4, yaw: -0.2}
