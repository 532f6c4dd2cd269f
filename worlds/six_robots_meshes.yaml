# six_robots.yaml with the burger drawn from visual meshes (models/burger_description: an STL body
# named by package://, OBJ tyres): the same physics, a ROS-package-style robot in the pictures.
name: six-robots-meshes
robot: ../models/burger_description/urdf/burger.urdf
tau_max: 0.02          # N m per wheel, below where the wheels slip on Bullet (~0.045 N m)
duration: 2.0          # s
dt: 0.001              # s
reference: {v: 0.2, omega: 0.5}
controller: {law: timeopt, gain: 1.0, alpha_max: auto}
graph: {topology: complete, pinned: [0]}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0, v: 0.00, omega: 0.0}
  - {x: -0.5, y: 0.5, yaw: 0.0, v: 0.05, omega: 1.0}
  - {x: -0.5, y: -0.5, yaw: 0.0, v: 0.10, omega: -1.0}
  - {x: -1.0, y: 1.0, yaw: 0.0, v: 0.15, omega: 0.5}
  - {x: -1.0, y: 0.0, yaw: 0.0, v: 0.22, omega: -0.5}
  - {x: -1.0, y: -1.0, yaw: 0.0, v: 0.12, omega: 1.5}
