# One Pioneer-3DX-class robot on Bullet with 9 N m motors: on the first tick both wheels slip (at
# rest its wheels grip up to about 3.4 N m each on Bullet: summary.json's support block). The
# paper's law, a deadbeat step on C, then overshoots every tick (a slipping wheel's inertia is 18x
# below C) and chatters between +-9 N m for the whole run; `relay` learns the traction limit and
# converges (ALGORITHM.md section 8, step 4).
name: pioneer-slip
robot: ../models/pioneer/pioneer.urdf
tau_max: 9.0                # N m per wheel, twice the mu m g r / 2 traction estimate
duration: 1.0               # s
dt: 0.001                   # s
reference: {v: 0.5, omega: 0.5}   # the leader's (m/s, rad/s)
controller: {law: relay}
convergence: {tol: 0.02}
graph: {topology: complete, pinned: [0]}
robots:
  - {x: 0.0, y: 0.0, yaw: 0.0, v: 0.0, omega: 0.0}
engine: bullet
