# Standing trap (issue 16): behavioural-cloning initialisation (bc_init 1000) and the
# discriminator trained on every rollout since its last update (disc_rollouts 3 = n_g),
# 8 seeds x 300k steps (standing still shows as a return of ~1000 that does not vary).
tasks: [Hopper-v4]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 300000
final_episodes: 10
methods: [sail-b]
bc_init: 1000
disc_rollouts: 3
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
