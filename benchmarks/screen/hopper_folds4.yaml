# Screening: sigma calibrated on 4 folds (each trajectory held out once), median.
tasks: [Hopper-v4]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 150000
final_episodes: 10
methods: [sail-b]
reward_kwargs: {red_kwargs: {calibration_folds: 4}}
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
