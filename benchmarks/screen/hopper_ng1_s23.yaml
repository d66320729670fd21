# Standing trap (issue 16): the discriminator trained every policy iteration (n_g 1, the
# paper's 3), on the seeds that stand still with the defaults (2, 3), 300k steps.
tasks: [Hopper-v4]
seeds: [2, 3]
total_steps: 300000
final_episodes: 10
methods: [sail-b]
n_g: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
