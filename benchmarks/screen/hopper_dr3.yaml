# Standing trap (issue 16): the discriminator trained on every rollout since its last update
# (disc_rollouts 3 = n_g; three Adam steps per update where the paper takes one), 8 seeds x 300k.
tasks: [Hopper-v4]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 300000
final_episodes: 10
methods: [sail-b]
disc_rollouts: 3
bc_init: 0  # the discriminator schedule alone
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
