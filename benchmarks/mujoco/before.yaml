# The same SAIL-b runs with the calibration before version 0.2 (one 20% split, the median), the
# reference the remedy is measured against on HalfCheetah.
#   sb3-sail benchmark --config benchmarks/mujoco/before.yaml --out runs/mujoco-before --workers 2
total_steps: 1000000
tasks: [HalfCheetah-v4]
methods: [sail-b]
seeds: [0, 1, 2]
reward_kwargs: {red_kwargs: {calibration_folds: 1, calibration_quantile: 0.5}}
# remedy.yaml's runs had the discriminator schedule and start of before 0.3
disc_rollouts: 1
bc_init: 0
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
