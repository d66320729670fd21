title: 'Ant-v4, 1M steps: SAIL-b with raw_actions and a discriminator gradient penalty of 10, seed 0'
intro: Archived from `benchmarks/runs/ant_raw_gp` at commit 71a7b6d.
setup:
  Ant-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
