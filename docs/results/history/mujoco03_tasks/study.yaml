title: 'MuJoCo, 1M steps: Walker2d, Reacher, Ant with the defaults of 0.3'
intro: Archived from `benchmarks/runs/mujoco03_tasks`, reported in `docs/results/mujoco/v03_tasks/README.md` at commit 71a7b6d.
setup:
  Ant-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Reacher-v4: 'TRPO, 80 expert trajectories subsampled every 20 (194 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Walker2d-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
