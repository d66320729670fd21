title: 'LunarLander (default): six methods, 3 seeds'
intro: Archived from `benchmarks/runs/lunar_lander`, reported in `docs/results/lunar_lander/README.md` at commit 71a7b6d.
setup:
  LunarLander: 'TRPO, 10 expert trajectories (full) (2855 pairs); discriminator: 3 gradient steps every 3 iterations; no cloned start; environment return, deterministic policies'
