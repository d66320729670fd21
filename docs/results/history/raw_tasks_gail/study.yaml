title: 'MuJoCo, 1M steps: GAIL with raw_actions, seed 0'
intro: Archived from `benchmarks/runs/raw_tasks_gail`, reported in `docs/results/mujoco/raw_tasks_gail/README.md` at commit 71a7b6d.
setup:
  HalfCheetah-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Hopper-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Walker2d-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
