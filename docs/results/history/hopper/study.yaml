title: 'Hopper-v4: six methods, 3 seeds, 1M steps'
intro: Archived from `benchmarks/runs/hopper`, reported in `docs/results/hopper/README.md` at commit 71a7b6d.
setup:
  Hopper-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; no cloned start; environment return, deterministic policies'
