# Figures 6-8 under timeopt on the paper's model, on the model with wheel spin inertia (c1 += Iw)
# and on Bullet (the controller is the same and does not know Iw): "On rigid bodies" in results.md.
name: fig6-8-rigid
world: fig6_8_six_robots.yaml
axes:
  engine:                   # named variants; the names are the legend of the overlay plots
    ideal: {engine: ideal, model.wheel_inertia: false}
    ideal_iw: {engine: ideal, model.wheel_inertia: true}
    bullet: {engine: bullet, model.wheel_inertia: false}
