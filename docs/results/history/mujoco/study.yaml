title: 'MuJoCo, 1M steps: SAIL-b with the calibration of 0.2 against GAIL'
intro: Archived from `benchmarks/runs/mujoco`, reported in `docs/results/mujoco/full/README.md` at commit 71a7b6d.
setup:
  HalfCheetah-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
  Hopper-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
