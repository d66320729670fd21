# Standing trap (issue 16): the policy's mean action initialised by behavioural cloning
# (bc_init: 1000 Adam steps of 64 pairs), on the seeds that stand still with the defaults
# (2, 3), 300k steps.
tasks: [Hopper-v4]
seeds: [2, 3]
total_steps: 300000
final_episodes: 10
methods: [sail-b]
bc_init: 1000
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
