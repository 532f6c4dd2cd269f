# Formations (beyond the paper, docs/ALGORITHM.md section 9): the three worlds of
# worlds/formation/ under timeopt-local and relay, on the ideal model and on Bullet.
#   tocsim sweep worlds/paper/formation.sweep.yaml
name: formation
world:
  - ../formation/wedge_figure8.yaml
  - ../formation/grid20_turn.yaml
  - ../formation/pioneer_column_slip.yaml
axes:
  controller.law: [timeopt-local, relay]
  engine: [ideal, bullet]
