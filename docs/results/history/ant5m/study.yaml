title: 'Ant-v4 at the paper''s 5M steps: SAIL-b with the defaults, seed 0'
intro: Archived from `benchmarks/runs/ant5m`, reported in `docs/results/mujoco/ant5m/README.md` at commit 71a7b6d.
setup:
  Ant-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
