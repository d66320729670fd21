title: 'Off-policy: SAC with SAIL-b and with GAIL (DAC), Hopper-v4, 100k steps'
intro: Archived from `benchmarks/runs/offpolicy`, reported in `docs/results/offpolicy/README.md` at commit 71a7b6d.
setup:
  Hopper-v4: 'SAC, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step per environment step (DAC''s schedule), no cloned start; environment return, deterministic policies'
