title: 'Screening of SAIL-b''s support trap: Hopper-v4 and Walker2d-v4, 150k-300k steps, many subsamples'
intro: Archived from `benchmarks/runs/trap_screen` at commit 71a7b6d.
setup:
  Hopper-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Walker2d-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
