# Screening: the support of the states alone (support_inputs: state), the calibration of 0.2.
tasks: [Hopper-v4]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 150000
final_episodes: 10
methods: [sail-b]
reward_kwargs: {support_inputs: state}
