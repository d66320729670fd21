title: 'MuJoCo, 1M steps: the run that version 0.4''s sigma bound changes (Walker2d-v4, SAIL-b, seed 1)'
intro: Archived from `benchmarks/runs/mujoco04`, reported in `docs/results/mujoco/v04/README.md` at commit 71a7b6d.
setup:
  Walker2d-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
