robot: bullet[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[leBot3-B[[[[[[[[[[[[[[[[[[[[eBoy3-B[[[[[consensus[leBot[[:../models/pioneer/pioneer.urdf
tau_max: 0.5
duration: 0.002
dt: 0.002
reference: {v: 0.2, omega: 0.5}
controller: {plugin: time ../mpiN4YAMopt_local_c, isolate: true, deadline: 0.5}
graph: {topology: star, center: 1}
robots:
  - {x: 0, y: 0, yaw: 0.5, v: 0.1, omega: 0}
  - {x: 1, y: 0}
