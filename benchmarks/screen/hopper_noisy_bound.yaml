# Sharp-support trap (issue 16), version 0.4: sigma bounded so that expert pairs with noisy
# actions (one expert std) keep a median r_red of 0.5. The bound binds on seeds 6 and 7 of the
# shipped Hopper subsamples (sigma 859 -> 614, 1683 -> 447); seed 5 is unbound and should repeat
# the 0.3 screen (hopper_bcinit_dr3: 1951) exactly.
tasks: [Hopper-v4]
seeds: [5, 6, 7]
total_steps: 300000
final_episodes: 10
methods: [sail-b]
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
