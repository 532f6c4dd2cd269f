# The paper job's manifest: `tocsim paper` runs these sweeps (each an ordinary sweep file, also
# runnable with `tocsim sweep`) into runs/paper/<sweep name>/ and writes renders/paper/results.md
# from the sections below. Every number in results.md comes from the runs; this file holds the
# paper's claims and numbers, and our prose. How to add a figure: README, "The paper job".
title: The paper's experiments, reproduced
sweeps:
  - laws.sweep.yaml          # figures 6-11 under every law (name: laws)
  - seeds.sweep.yaml         # figure 9's noise world over 20 seeds (name: fig9-seeds)
  - rigid.sweep.yaml         # figures 6-8 on ideal, ideal + wheel inertia, Bullet (name: fig6-8-rigid)
  - bullet.sweep.yaml        # timeopt and relay on Bullet, also where the wheels slip (name: bullet)
  - formation.sweep.yaml     # beyond the paper: formations on both engines (name: formation)
facts: laws                  # {tau_max}, {dt}, ... in text: the values over this sweep's runs

sections:
  - text: |
      Made by `tocsim paper` (`scripts/paper.sh`) from the manifest `worlds/paper/paper.yaml` and
      its sweep files, on the ideal model: TurtleBot3-Burger-class robots (models/burger),
      tau_max = {tau_max} N m, dt = {dt} s, tol = {tol} of E0 (as the runs had them). Worlds:
      `worlds/paper/`. Runs (trace.csv, summary.json): `runs/paper/<sweep>/runs/NNNN/`, with each
      sweep's `sweep.csv` and `sweep.md` next to them. `n.c.` = not converged within the time
      given; a run that has not converged is run again {extend.factor}x longer, up to
      {extend.max_duration} s.

      Laws: `consensus` is the paper's baseline (alpha = 1, k = 1); `saturated-linear` is
      `consensus` with the largest no-overshoot gain k = 1 / (dt max H_ii), clamped per motor (the
      fair baseline of ALGORITHM.md section 7); `timeopt` is the paper's law with alpha_max = auto;
      `timeopt-raw` the same law uncapped (alpha_max = inf, it chatters); `timeopt-local` is our
      distributed variant; `relay` the law at the limit (below).

      T* is the lower bound no controller can beat under the torque limit; t_c / T* is how far a
      law is from it. `saturated` is the share of ticks before t_c with some motor at tau_max;
      `overshoot` is the largest excursion of a wheel-speed error past zero, in % of E0; `swings`
      the most times one wheel's error swings across the tolerance band.

  - table:
      sweep: laws
      rows: [world, law]
      columns:
        - {head: robots, metric: n_robots, format: "%.0f"}
        - {head: edges, metric: graph.edge_count, format: "%.0f"}
        - {head: "t_c (s)", metric: convergence_time, format: "%.3f", none: n.c.}
        - {head: "T* (s)", metric: lower_bound, format: "%.4f"}
        - {head: "t_c / T*", metric: optimality_ratio, format: "%.2f"}
        - {head: saturated, metric: saturated_fraction, scale: 100, format: "%.0f%%"}
        - {head: overshoot, metric: overshoot, scale: 100, format: "%.1f%%"}
        - {head: swings, metric: max_crossings, format: "%.0f"}

  - text: |
      ## The paper's claims, and what we measure

  - claim:
      figure: Figs. 6-8
      claim: the time-optimal law converges several times faster than the baseline.
      paper: 1.5 s vs 0.4 s, 3.75x
      sweep: laws
      measures:
        - {what: "t_c, consensus (alpha = 1, k = 1)", paper: 1.5 s, metric: convergence_time, where: {world: fig6-8, law: consensus}, format: "%.2f s"}
        - {what: "t_c, timeopt", paper: 0.4 s, metric: convergence_time, where: {world: fig6-8, law: timeopt}, format: "%.3f s"}
        - {what: "speed-up, consensus / timeopt", paper: 3.75x, metric: convergence_time, where: {world: fig6-8, law: consensus}, over: {world: fig6-8, law: timeopt}, format: "%.0fx", check: "> 1"}
        - {what: "t_c, saturated-linear (the fair baseline)", metric: convergence_time, where: {world: fig6-8, law: saturated-linear}, format: "%.3f s"}
        - {what: "speed-up, saturated-linear / timeopt", metric: convergence_time, where: {world: fig6-8, law: saturated-linear}, over: {world: fig6-8, law: timeopt}, format: "%.2fx"}
      note: |
        The claim holds in kind and is larger here, because the k = 1 baseline never uses the
        motors' torque (it is slow for any robot: its time is ln(1/tol) / lambda_min(H),
        independent of tau_max). Against the fair saturated-linear baseline (k = 1 / (dt max H_ii),
        clamped) the speed-up is gone: most of the paper's speed-up comes from using the torque
        at all, not from the switching.

  - claim:
      figure: Fig. 7
      claim: at least one motor sits at its extremal throughout the motion.
      paper: throughout
      sweep: laws
      measures:
        - {what: "ticks before t_c with some motor at tau_max, timeopt", paper: 100 %, metric: saturated_fraction, where: {world: fig6-8, law: timeopt}, scale: 100, format: "%.0f %%"}
      note: |
        Under timeopt some motor is at tau_max on every tick until alpha reaches its cap
        alpha_max (the sampled law's no-overshoot limit, ALGORITHM.md section 4), then the law is
        linear. Without the cap the law chatters at tau_max forever (next claim, and the tests).

  - claim:
      figure: The cap's price
      claim: the raw law (alpha_max = inf, `timeopt-raw`) sits at tau_max throughout, as the paper claims, and is faster, but never settles.
      paper: throughout
      sweep: laws
      measures:
        - {what: "ticks before t_c at tau_max, timeopt-raw", paper: 100 %, metric: saturated_fraction, where: {world: fig6-8, law: timeopt-raw}, scale: 100, format: "%.0f %%"}
        - {what: "t_c, timeopt-raw", metric: convergence_time, where: {world: fig6-8, law: timeopt-raw}, format: "%.3f s"}
        - {what: "t_c / T*, timeopt-raw", metric: optimality_ratio, where: {world: fig6-8, law: timeopt-raw}, format: "%.2f"}
        - {what: "t_c, timeopt (capped)", metric: convergence_time, where: {world: fig6-8, law: timeopt}, format: "%.3f s"}
        - {what: "final error E, timeopt-raw", metric: final_error, where: {world: fig6-8, law: timeopt-raw}, format: "%.3g rad/s"}
        - {what: "final error E, timeopt (capped)", metric: final_error, where: {world: fig6-8, law: timeopt}, format: "%.3g rad/s"}
      note: |
        The raw law's wheel speeds chatter by up to dt tau_max / (c1 - |c2|) and its torques flip
        between +-tau_max on every tick forever. The cap trades that speed for a law that comes to
        rest.

  - claim:
      figure: Fig. 9
      claim: with noise, under 2 % error in wheel speed and under 10 % in wheel acceleration.
      paper: under 2 % and under 10 %
      sweep: laws
      measures:
        - {what: "t_c, timeopt", metric: convergence_time, where: {world: fig9-noise, law: timeopt}, format: "%.3f s"}
        - {what: "speed error after t_c, RMS (% of E0)", metric: steady_state.speed_error_rms_rel, where: {world: fig9-noise, law: timeopt}, scale: 100, format: "%.2f %%"}
        - {what: "speed error after t_c, max (% of E0)", paper: "< 2 %", metric: steady_state.speed_error_max_rel, where: {world: fig9-noise, law: timeopt}, scale: 100, format: "%.2f %%", check: "< 2"}
        - {what: "acceleration error after t_c, RMS (% of the initial acceleration)", metric: steady_state.accel_error_rms_rel, where: {world: fig9-noise, law: timeopt}, scale: 100, format: "%.1f %%"}
        - {what: "acceleration error after t_c, max", paper: "< 10 %", metric: steady_state.accel_error_max_rel, where: {world: fig9-noise, law: timeopt}, scale: 100, format: "%.1f %%", check: "< 10"}
        - {what: "ticks after t_c with a motor at tau_max", metric: steady_state.torque_saturated_fraction, where: {world: fig9-noise, law: timeopt}, scale: 100, format: "%.0f %%"}
        - {what: "speed measurement noise (std)", paper: not given, metric: noise.speed_std, where: {world: fig9-noise, law: timeopt}, format: "%g rad/s"}
        - {what: "torque disturbance (std)", paper: not given, metric: noise.torque_std, where: {world: fig9-noise, law: timeopt}, format: "%g N m"}
      note: |
        Where the acceleration claim does not hold, the reason is the cap: the capped law
        (alpha_max = 1 / (dt k max H)) passes measurement noise through at a gain of about 1/dt,
        so the wheel acceleration is as noisy as the speed measurement divided by dt. The same
        world over 20 seeds is below ("With noise").

  - claim:
      figure: Fig. 10
      claim: convergence time vs number of robots (complete graph).
      paper: both that more robots converge faster and that they converge slower
      sweep: laws
      measures:
        - {what: "t_c, timeopt, n = 3", metric: convergence_time, where: {world: fig10-n3, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, timeopt, n = 4", metric: convergence_time, where: {world: fig10-n4, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, timeopt, n = 5", metric: convergence_time, where: {world: fig10-n5, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, timeopt, n = 6", metric: convergence_time, where: {world: fig10-n6, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, consensus, n = 3", metric: convergence_time, where: {world: fig10-n3, law: consensus}, format: "%.2f s"}
        - {what: "t_c, consensus, n = 6", metric: convergence_time, where: {world: fig10-n6, law: consensus}, format: "%.2f s"}
        - {what: "T*, n = 3", metric: lower_bound, where: {world: fig10-n3, law: timeopt}, format: "%.4f s"}
        - {what: "T*, n = 6", metric: lower_bound, where: {world: fig10-n6, law: timeopt}, format: "%.4f s"}
        - {what: "t_c / T*, timeopt, n = 3", metric: optimality_ratio, where: {world: fig10-n3, law: timeopt}, format: "%.2f"}
        - {what: "t_c / T*, timeopt, n = 6", metric: optimality_ratio, where: {world: fig10-n6, law: timeopt}, format: "%.2f"}
        - {what: "more robots, slower: t_c (n = 6) / t_c (n = 3), timeopt", metric: convergence_time, where: {world: fig10-n6, law: timeopt}, over: {world: fig10-n3, law: timeopt}, format: "%.2f", check: "> 1"}
        - {what: "more robots, slower: t_c (n = 6) / t_c (n = 3), consensus", metric: convergence_time, where: {world: fig10-n6, law: consensus}, over: {world: fig10-n3, law: consensus}, format: "%.2f", check: "> 1"}
      note: |
        T* does not grow with n here (the robot furthest from the reference is among the first
        three), so the growth is the law's own. With one global alpha, the busiest motor of the
        team sets the pace and every other robot moves slower than it could; in a complete graph
        each robot's torque also mixes in the errors of all the others, so the more robots, the
        further each one is from its own bang-bang path. Under the k = 1 baseline the time grows
        with n too, because lambda_min(H) of a complete graph pinned at one robot shrinks with n.
        Our answer to the paper's contradiction: more robots converge slower, under every law.

  - claim:
      figure: Fig. 11
      claim: removing edges slows convergence, and with four pairs removed the law oscillates.
      paper: slower with fewer edges; oscillation without four pairs
      sweep: laws
      measures:
        - {what: "t_c, timeopt, complete", metric: convergence_time, where: {world: fig11a-complete, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, timeopt, without 6-4 and 6-5", metric: convergence_time, where: {world: fig11b-minus-2, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, timeopt, without four pairs", metric: convergence_time, where: {world: fig11c-minus-4, law: timeopt}, format: "%.3f s"}
        - {what: "t_c, consensus: complete", metric: convergence_time, where: {world: fig11a-complete, law: consensus}, format: "%.2f s"}
        - {what: "t_c, consensus: without 6-4 and 6-5", metric: convergence_time, where: {world: fig11b-minus-2, law: consensus}, format: "%.2f s"}
        - {what: "t_c, consensus: without four pairs", metric: convergence_time, where: {world: fig11c-minus-4, law: consensus}, format: "%.2f s"}
        - {what: "slower with fewer edges: without 6-4, 6-5 / complete, timeopt", paper: "> 1", metric: convergence_time, where: {world: fig11b-minus-2, law: timeopt}, over: {world: fig11a-complete, law: timeopt}, format: "%.3f", check: ">= 1"}
        - {what: "slower with fewer edges: without four pairs / without 6-4, 6-5, timeopt", paper: "> 1", metric: convergence_time, where: {world: fig11c-minus-4, law: timeopt}, over: {world: fig11b-minus-2, law: timeopt}, format: "%.3f", check: ">= 1"}
        - {what: "swings across the 2 % band, timeopt, complete", metric: max_crossings, where: {world: fig11a-complete, law: timeopt}, format: "%.0f"}
        - {what: "swings across the 2 % band, timeopt, without four pairs", paper: oscillates, metric: max_crossings, where: {world: fig11c-minus-4, law: timeopt}, format: "%.0f", check: "> 1"}
      note: |
        The k = 1 baseline's time does not change at all: its slowest mode is the followers moving
        together against the leader, which only the edges from robot 0 carry, and no removed pair
        touches robot 0. Under timeopt the missing edges cost a few ticks. With alpha capped at the
        no-overshoot gain the sampled law settles without ringing; the paper's oscillatory Fig. 11c
        looks like the uncapped law's chatter (run a world with `alpha_max: inf` to see it).

  - text: |
      ## With noise, over 20 seeds (a study the paper lacks)

      The paper shows one noisy run (Fig. 9). Its world here over noise seeds 1-20 (sweep
      `fig9-seeds`, `worlds/paper/seeds.sweep.yaml`): the mean over the converged runs and the 95 %
      Student-t confidence interval of the mean. `reversals` counts the torque sign flips after t_c
      over all seeds: the law's chatter under noise.

  - table:
      sweep: fig9-seeds
      rows: [controller.law]
      columns:
        - {head: converged, stat: converged}
        - {head: "mean t_c (s)", metric: convergence_time, stat: mean, format: "%.4f"}
        - {head: "t_c 95 % CI (s)", metric: convergence_time, stat: ci, format: "+-%.2g"}
        - {head: "mean t_c / T*", metric: optimality_ratio, stat: mean, format: "%.3f"}
        - {head: "t_c / T* 95 % CI", metric: optimality_ratio, stat: ci, format: "+-%.2g"}
        - {head: "worst t_c / T*", metric: optimality_ratio, stat: max, format: "%.3f"}
        - {head: "reversals after t_c (all seeds)", metric: reversals, stat: sum, format: "%.0f"}

  - text: |
      ## On rigid bodies

      The world of figures 6-8 under timeopt on the paper's model, on the model with wheel spin
      inertia (c1 += Iw), and on Bullet (URDF robots on btMultiBody, contact and friction; the
      controller is the same and does not know Iw):

  - table:
      sweep: fig6-8-rigid
      rows: [engine]
      columns:
        - {head: "t_c (s)", metric: convergence_time, format: "%.3f", none: n.c.}
        - {head: "T* (s)", metric: lower_bound, format: "%.4f"}
        - {head: "t_c / t_c ideal", metric: convergence_time, over: {engine: ideal}, format: "%.3f"}
        - {head: "t_c / t_c ideal+Iw", metric: convergence_time, over: {engine: ideal_iw}, format: "%.3f"}
        - {head: "slip max (m/s)", metric: slip.max, format: "%.2g"}

  - text: |
      The wheel inertia the paper leaves out explains part of the gap; the rest is the rigid
      body's own coupling (the centre of mass sits off the axle). At tau_max = 0.05 N m instead of
      0.02 the burger's wheels slip on Bullet (the load shifts onto the caster) and the rigid-body
      team converges several times slower than the model predicts: run `tocsim compare` with a
      larger tau_max to see it.

      ## relay: a law at the physical limit

      `relay` (ALGORITHM.md section 8) passes the reference on one hop per tick in messages and
      drives each robot straight to it in minimum time, the last tick deadbeat. No law whose
      information moves one hop per tick can land every robot before the relay bound
      T_d = max_i (d_i dt + T*_i) (d_i: robot i's hops from a pinned robot, T*_i its own bound;
      at most T* + d_max dt); relay lands exactly on its tick-rounded value
      max_i (d_i + ceil(T*_i / dt)) dt. `landed` is the first tick at which E <= 1e-9 E0: t_c's
      2 % band lets a law read as faster than the bound it cannot beat.

  - table:
      sweep: laws
      where: {law: relay}
      rows: [world]
      columns:
        - {head: "T* (s)", metric: lower_bound, format: "%.4f"}
        - {head: d_max, metric: max_hops, format: "%.0f"}
        - {head: "relay bound (s)", metric: relay_bound, format: "%.4f"}
        - {head: "relay landed (s)", metric: landing_time, format: "%.4f", none: never}
        - {head: "timeopt t_c / T*", metric: optimality_ratio, where: {law: timeopt}, format: "%.3f"}
        - {head: "relay t_c / T*", metric: optimality_ratio, format: "%.3f"}
        - {head: relay reversals, metric: reversals, format: "%.0f"}
        - {head: timeopt reversals, metric: reversals, where: {law: timeopt}, format: "%.0f"}

  - text: |
      On Bullet (`pioneer-slip`: one pioneer at tau_max 9 N m, whose wheels slip from the first
      tick):

  - table:
      sweep: bullet
      rows: [world, controller.law]
      columns:
        - {head: "t_c (s)", metric: convergence_time, format: "%.3f", none: n.c.}
        - {head: "T* (s)", metric: lower_bound, format: "%.4f"}
        - {head: reversals, metric: reversals, format: "%.0f"}
        - {head: final E / E0, metric: final_error, per: E0, format: "%.2g"}
        - {head: "slip max (m/s)", metric: slip.max, format: "%.2g"}

  - text: |
      ## Pictures

  - plots:
      overlay:
        - {name: fig6-8, sweep: laws, where: {world: fig6-8}, by: law, t_max: 0.6}
        - {name: fig9-noise, sweep: laws, where: {world: fig9-noise}, by: law, t_max: 0.6}
        - {name: fig6-8-rigid, sweep: fig6-8-rigid, by: engine, t_max: 0.6}
      bars:
        - file: fig10_robots.png
          sweep: laws
          title: "Fig. 10: convergence time vs number of robots (complete graph)"
          x_label: team
          group_by: world
          groups: {fig10-n3: 3 robots, fig10-n4: 4 robots, fig10-n5: 5 robots, fig10-n6: 6 robots}
          series: law
        - file: fig11_topology.png
          sweep: laws
          title: "Fig. 11: convergence time vs topology (6 robots)"
          x_label: graph
          group_by: world
          groups: {fig11a-complete: complete, fig11b-minus-2: "without 6-4, 6-5", fig11c-minus-4: without four pairs}
          series: law

  - text: |
      ## Formations (beyond the paper)

      The paper's title asks for robots that form and hold a shape; its laws only agree on a
      velocity. `formation:` (docs/ALGORITHM.md section 9) adds a virtual leader that moves with
      the reference twist, one slot per robot on it, and a Kanayama tracker that turns each
      robot's slot and measured pose into its own wheel-speed reference q_i*; the velocity law is
      the inner loop on q_i*, its feedforward unscaled. `wedge-figure8`: six burgers in a wedge on
      a figure eight of radius 1 m; `grid20-turn`: twenty burgers close a loose grid into a tight
      5 x 4 one that then turns; `pioneer-column-slip`: four pioneers in a column at tau_max 9 N m,
      where the wheels slip (path graph: under relay each robot learns the leader one hop later).
      F is the formation error max_i |p_i - s_i| on the true poses; t_f the first time after which
      F stays within tol (0.02 m); `n.s.` = never settled in the run. T* does not apply (the
      targets move). `saturated` is the share of ticks before t_c with some motor at tau_max.

  - table:
      sweep: formation
      rows: [world, controller.law, engine]
      columns:
        - {head: robots, metric: n_robots, format: "%.0f"}
        - {head: "t_f (s)", metric: formation.settle_time, format: "%.2f", none: n.s.}
        - {head: "final F (m)", metric: formation.final_error_m, format: "%.3g"}
        - {head: "max F (m)", metric: formation.max_error_m, format: "%.3g"}
        - {head: "F rms last s (m)", metric: formation.rms_error_last_s_m, format: "%.2g"}
        - {head: saturated, metric: saturated_fraction, scale: 100, format: "%.0f%%"}
        - {head: "slip max (m/s)", metric: slip.max, format: "%.2g"}

  - text: |
      On the ideal model both laws settle every world, within a few milliseconds of each other:
      the shape's own dynamics (bandwidth w_n = min(2, inner rate / 2, sqrt(a_max / L)) 1/s,
      corrections bounded by what tau_max gives) set the pace, not the inner law. On Bullet
      timeopt-local settles the wedge and the grid at the model's t_f (final F 8 mm and 11 mm:
      the rigid body's own coupling, which the model C leaves out), and
      relay holds the slipping pioneers, where timeopt-local, whose gain is near 1/dt on C,
      chatters on wheels that slip. relay does not hold the burger formations on Bullet: its slip
      detector still reads part of the chassis' own motion in a turn as slip and backs the torque
      limit off (the gyro's pitch term, which takes a pitching chassis out of the test, and the
      engine's per-island energy re-runs brought the wedge's final F from 1.4 m to 0.82 m and the
      grid's from 2.85 m to 2.26 m, not to the model's); the robots then fall behind, meet, and
      push each other. With the back-off switched
      off in a test build, relay on Bullet settled an earlier, 55 s version of the wedge world like
      timeopt-local (final F 3.2 mm, no contact).

      ![wedge-figure8 at t = 24 s: each burger in its slot ring, the leader's path](../formation/wedge_figure8.png)

      `wedge-figure8` under timeopt-local on the ideal model at t = 24 s (`renders/formation/`,
      remade as the README says): each robot in the ring of its slot, the leader's path solid
      behind and faint ahead; F(t) and the paths over the slots:
      [formation_error.png](../formation/formation_error.png),
      [formation_paths.png](../formation/formation_paths.png).
