title: 'MuJoCo, 1M steps: SAIL-b and GAIL with the package''s defaults'
intro: 'SAIL-b and GAIL on five MuJoCo tasks with the package''s defaults (TRPO with the paper''s settings, 4 expert trajectories of the shipped demonstrations subsampled every 20), 1M steps per run (the paper: 3M, Reacher 1M, Ant 5M), final policy and best checkpoint over 50 deterministic episodes. The runs: `sb3-sail benchmark --config benchmarks/studies/mujoco.yaml --out runs/mujoco --workers 2` (about 15-25 minutes a run on 2 cores; HalfCheetah''s seed 3 was run in addition). SAIL-b''s runs were made with version 0.5, GAIL''s with 0.3; neither method''s reward or defaults changed since.'
setup:
  Ant-v4: '- SAIL-b: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies

    - GAIL: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  HalfCheetah-v4: '- SAIL-b: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies

    - GAIL: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Hopper-v4: '- SAIL-b: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies

    - GAIL: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Reacher-v4: '- SAIL-b: TRPO, 80 expert trajectories subsampled every 20 (194 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies

    - GAIL: TRPO, 80 expert trajectories subsampled every 20 (194 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
  Walker2d-v4: '- SAIL-b: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the sampled actions, unclipped (raw_actions); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies

    - GAIL: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
