title: LunarLander variants and absorbing states
intro: Archived from `benchmarks/runs/lunar_lander_study`, reported in `docs/results/lunar_lander_study/README.md` at commit 71a7b6d.
setup:
  LunarLander: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
  LunarLander-goal-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
  LunarLander-no-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
