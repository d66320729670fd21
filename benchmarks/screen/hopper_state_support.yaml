# Screening: the support of the states alone (support_inputs: state), the calibration of 0.2.
tasks: [Hopper-v4]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 150000
final_episodes: 10
methods: [sail-b]
reward_kwargs: {support_inputs: state}
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
