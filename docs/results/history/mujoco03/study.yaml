title: 'MuJoCo, 1M steps: SAIL-b and GAIL with the defaults of 0.3'
intro: Archived from `benchmarks/runs/mujoco03`, reported in `docs/results/mujoco/v03/README.md` at commit 71a7b6d.
setup:
  HalfCheetah-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Hopper-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
