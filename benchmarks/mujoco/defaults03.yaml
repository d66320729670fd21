# Issue 16, step 2 with the defaults of version 0.3 (behavioural-cloning initialisation,
# bc_init 1000; the discriminator trained on every rollout since its last update,
# disc_rollouts = n_g): SAIL-b and GAIL, 1M TRPO steps, Hopper (5 seeds) and HalfCheetah
# (3 seeds), SAIL-b first.
#   sb3-sail benchmark --config benchmarks/mujoco/defaults03.yaml --out runs/mujoco03 --workers 2
total_steps: 1000000
grids:
  - tasks: [Hopper-v4]
    methods: [sail-b]
    seeds: [0, 1, 2, 3, 4]
  - tasks: [HalfCheetah-v4]
    methods: [sail-b]
    seeds: [0, 1, 2]
  - tasks: [Hopper-v4]
    methods: [gail]
    seeds: [0, 1, 2, 3, 4]
  - tasks: [HalfCheetah-v4]
    methods: [gail]
    seeds: [0, 1, 2]
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
