# The paper's worlds (figures 6-11) under every law of the study: the main table of
# renders/paper/results.md (`tocsim paper`, manifest paper.yaml). Runs alone too:
#   tocsim sweep worlds/paper/laws.sweep.yaml
name: laws
world:                      # the first axis, `world`: each a base world of this folder
  - fig6_8_six_robots.yaml
  - fig9_noise.yaml
  - fig10_n3.yaml
  - fig10_n4.yaml
  - fig10_n5.yaml
  - fig10_n6.yaml
  - fig11a_complete.yaml
  - fig11b_minus_6_4_6_5.yaml
  - fig11c_minus_four_pairs.yaml
axes:
  law:                      # named variants: each sets the controller keys together
    # the paper's baseline, alpha = 1, k = 1; it runs for tens of seconds, so log every 4th tick
    consensus: {controller.law: consensus, controller.gain: 1, controller.alpha_max: auto, log_every: 4}
    # consensus with the largest no-overshoot gain k = 1 / (dt max H_ii), clamped per motor
    saturated-linear: {controller.law: consensus, controller.gain: auto, controller.alpha_max: auto}
    # the paper's law, alpha capped at the sampled law's no-overshoot limit
    timeopt: {controller.law: timeopt, controller.gain: 1, controller.alpha_max: auto}
    # the same law uncapped: it chatters
    timeopt-raw: {controller.law: timeopt, controller.gain: 1, controller.alpha_max: inf}
    # our distributed variant
    timeopt-local: {controller.law: timeopt-local, controller.gain: 1, controller.alpha_max: auto}
    # the law at the limit (docs/ALGORITHM.md section 8)
    relay: {controller.law: relay, controller.gain: 1, controller.alpha_max: auto}
extend: {factor: 4, max_duration: 120}   # not converged in 3 s: 12 s, 48 s, then 120 s
