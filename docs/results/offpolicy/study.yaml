title: 'Off-policy: SAC with SAIL-b on Hopper-v4, 300k steps'
intro: 'SAC (rl-baselines3-zoo''s MuJoCo settings, SB3''s defaults and 10k random steps first; one environment) on SAIL-b''s reward with absorbing states, the replay buffer relabelled by the current discriminator (`SAILReplayBuffer`, `SAILReplayCallback`), a discriminator step every 10 environment steps, Hopper-v4, 300k steps, 3 seeds. The runs: `sb3-sail benchmark --config benchmarks/studies/offpolicy.yaml --out runs/offpolicy --workers 2` (2-2.7 hours a run on 2 cores).'
setup:
  Hopper-v4: 'SAC, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step every 10 environment steps, no cloned start; environment return, deterministic policies'
