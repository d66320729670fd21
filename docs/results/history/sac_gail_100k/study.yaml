title: 'Off-policy: SAC with GAIL (DAC), Hopper-v4, 100k steps, 3 seeds, a discriminator step every 10 env steps'
intro: Archived from `benchmarks/runs/sac_gail_100k`, reported in `docs/results/offpolicy_gail100k/README.md` at commit 71a7b6d.
setup:
  Hopper-v4: 'SAC, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step every 10 environment steps, no cloned start; environment return, deterministic policies'
