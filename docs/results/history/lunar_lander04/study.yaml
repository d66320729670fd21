title: 'LunarLander with the 0.3/0.4 defaults: SAIL-b and SAIL, default and no-terminal'
intro: Archived from `benchmarks/runs/lunar_lander04`, reported in `docs/results/lunar_lander04/README.md` at commit 71a7b6d.
setup:
  LunarLander: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  LunarLander-no-terminal: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
