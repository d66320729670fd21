# Standing trap (issue 16): seeds that hop with the defaults (0, 4), trained on the subsample
# of seed 2 (offsets 16, 5, 2, 5: three of four trajectories keep a pair of the expert's first
# 5 steps), 200k steps.
tasks: [Hopper-v4]
seeds: [0, 4]
demo_seed: 2
total_steps: 200000
final_episodes: 10
methods: [sail-b]
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
