# Standing trap (issue 16): the seeds that stand still with the defaults (2, 3), trained on the
# demonstrations' subsample of seed 0 (offsets 17, 12, 10, 5: no pair of the expert's first
# 5 steps) instead of their own (2: 16, 5, 2, 5; 3: 16, 1, 3, 4), 200k steps.
tasks: [Hopper-v4]
seeds: [2, 3]
demo_seed: 0
total_steps: 200000
final_episodes: 10
methods: [sail-b]
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
