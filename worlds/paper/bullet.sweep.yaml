# The paper's law and relay on Bullet: figures 6-8, and one pioneer at tau_max 9 N m whose wheels
# slip from the first tick (worlds/pioneer_slip.yaml).
name: bullet
world: [fig6_8_six_robots.yaml, ../pioneer_slip.yaml]
axes:
  engine: [bullet]
  controller.law: [timeopt, relay]
