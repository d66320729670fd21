title: 'Off-policy: SAC with SAIL-b and with GAIL (DAC), discriminator learning rate 3e-5, Hopper-v4, 100k steps'
intro: Archived from `benchmarks/runs/offpolicy_disc/lr3e-5`, reported in `docs/results/offpolicy_lr3e-5/README.md` at commit 71a7b6d.
setup:
  Hopper-v4: 'SAC, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step per environment step (DAC''s schedule), no cloned start; environment return, deterministic policies'
