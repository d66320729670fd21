title: 'LunarLander: the signed reward sail-s (r_red * (1 - D) - D), 3 seeds, 400k steps'
intro: Archived from `benchmarks/runs/lunar_lander_signed`, reported in `docs/results/lunar_lander_signed/README.md` at commit 71a7b6d.
setup:
  LunarLander: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  LunarLander-goal-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
