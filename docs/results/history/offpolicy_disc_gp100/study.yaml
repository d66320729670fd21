title: 'Off-policy: SAC with SAIL-b, discriminator gradient penalty 100, Hopper-v4, 100k steps, seed 1'
intro: Archived from `benchmarks/runs/offpolicy_disc/gp100` at commit 71a7b6d.
setup:
  Hopper-v4: 'SAC, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step per environment step (DAC''s schedule), no cloned start; environment return, deterministic policies'
