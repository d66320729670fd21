title: LunarLander, absorbing states with one absorbing pair per trajectory (absorbing_pairs=once), seed 0
intro: Archived from `benchmarks/runs/lunar_lander_absorbing_once`, reported in `docs/results/lunar_lander_absorbing_once/README.md` at commit 71a7b6d.
setup:
  LunarLander: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
  LunarLander-goal-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
