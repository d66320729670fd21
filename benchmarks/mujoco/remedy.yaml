# Issue 16, step 2 (first part): SAIL-b with the package's defaults (the support calibration of
# version 0.2: 4 folds, the 0.75 quantile) against GAIL, 1M TRPO steps, on the task the trap
# was found on (Hopper, 5 seeds) and the one where the support term made SAIL-b strong
# (HalfCheetah, 3 seeds). HalfCheetah first: it is the check that the remedy keeps what worked.
#   sb3-sail benchmark --config benchmarks/mujoco/remedy.yaml --out runs/mujoco --workers 2
total_steps: 1000000
grids:
  - tasks: [HalfCheetah-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2]
  - tasks: [Hopper-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2, 3, 4]
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
