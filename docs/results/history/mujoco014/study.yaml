title: 'MuJoCo, 1M steps: SAIL-b and GAIL with the defaults of 0.5 to 0.14, before the fading pull to the clone'
intro: Archived from `docs/results/mujoco` at commit 9f44052 (after version 0.14.0), where its full report is. SAIL-b's runs were made with version 0.5, GAIL's with 0.3, by `sb3-sail benchmark --config benchmarks/studies/mujoco.yaml`; since commit 8287ba0 the runner adds a fading pull to the clone (`bc_reg=10 bc_reg_decay=200000`), and the current [MuJoCo](../../mujoco/README.md) study holds the reruns with it.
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
