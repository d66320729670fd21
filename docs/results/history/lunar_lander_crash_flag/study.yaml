title: LunarLander variants with a crash flag in the observation
intro: Archived from `benchmarks/runs/lunar_lander_crash_flag`, reported in `docs/results/lunar_lander_crash_flag/README.md` at commit 71a7b6d.
setup:
  LunarLander-goal-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); crash flag in the observation (the paper''s numbers are without it); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
  LunarLander-no-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); crash flag in the observation (the paper''s numbers are without it); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
