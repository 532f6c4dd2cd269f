name: grid
robot: ../models/burger/burger.urdf
wheels: {left_joint: wheel_left_joint, right_joint: wheel_right_joint}
tau_max: 0.02
duration: 0.01
dt: 0.001
log_every: 2
reference: [{t: 0, v: 0.2, omega: 0.5}, {t: 0.005, v: 0.1, omega: 0}]
controller: {law: timeopt-local, gain: auto, alpha_max: inf}
graph: {topology: custom, directed: true, pinned: [0, 1], edges: [[0, 2], [1, 3]], remove: [[0, 2]], center: 0}
robots: {count: 4, columns: 2, spacing: 0.5, yaw: 0.1, v: [0, 0.2], omega: [-1, 1]}
noise: {seed: 7, speed_std: 0.01, torque_std: 0.001}
convergence: {tol: 0.05}
model: {wheel_inertia: true}
engine: bullet
ground: {friction: 0.8, rolling_friction: 0.01, spinning_friction: 0.0, restitution: 0.0}
bullet: {solver_iterations: 20, substeps: 2, contact_erp: 0.2, max_joint_speed: 100}
