# Six TurtleBot3-Burger-class robots on a path graph under an external controller plugin: the
# distributed time-optimal law re-implemented in C (examples/plugins/timeopt_local_c). A bare
# plugin name is looked up next to this file, then in the build's plugins/ folder (see
# examples/plugins/README.md); `cmake --build build` puts it there.
name: plugin-example
robot: ../models/burger/burger.urdf
tau_max: 0.02          # N m per wheel, below where the wheels slip on Bullet (~0.045 N m)
duration: 3.0          # s
dt: 0.001              # s
reference: {v: 0.2, omega: 0.5}
controller: {plugin: timeopt_local_c, gain: 1.0, alpha_max: auto}
graph: {topology: path, pinned: [0]}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0, v: 0.00, omega: 0.0}
  - {x: -0.5, y: 0.5, yaw: 0.0, v: 0.05, omega: 1.0}
  - {x: -0.5, y: -0.5, yaw: 0.0, v: 0.10, omega: -1.0}
  - {x: -1.0, y: 1.0, yaw: 0.0, v: 0.15, omega: 0.5}
  - {x: -1.0, y: 0.0, yaw: 0.0, v: 0.22, omega: -0.5}
  - {x: -1.0, y: -1.0, yaw: 0.0, v: 0.12, omega: 1.5}
