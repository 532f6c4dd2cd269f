# Figure 9's noise world over 20 noise seeds (the paper shows one noisy run): mean and 95 %
# Student-t confidence interval of t_c and t_c / T* per law, in renders/paper/results.md.
name: fig9-seeds
world: fig9_noise.yaml
axes:
  controller.law: [consensus, timeopt, timeopt-local, relay]   # gain 1, alpha_max auto: the world's
  log_every: [100]          # only the summaries are read
seeds: 20
extend: {factor: 4, max_duration: 120}
