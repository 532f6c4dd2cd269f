# t_c against the torque limit for the paper's law and our distributed variant, over 5 noise seeds
# (speed noise on, so the seeds differ). 30 short ideal-engine runs: `tocsim sweep` takes seconds.
name: tau-vs-law
world: ../../worlds/six_robots.yaml
axes:
  tau_max: [0.02, 0.05, 0.1]
  controller.law: [timeopt, timeopt-local]
  duration: [0.6]
  noise.speed_std: [0.02]
seeds: 5
