# Issue 14: SAC + GAIL (DAC's reward: absorbing states, gradient penalty) on Hopper-v4 from the
# shipped demonstrations, the settings of hopper_sac_300k.yaml (SAIL-b) but 100k steps: what one
# session of this 2-core machine affords beside other runs (about 17 steps/s after SAC's 10k
# random steps, 1.5 h a seed). Compared with SAIL-b's evaluations at the same steps.
#   sb3-sail benchmark --config benchmarks/offpolicy/hopper_sac_gail_100k.yaml --out runs/sac_gail_100k --workers 1
tasks: [Hopper-v4]
methods: [gail]
seeds: [0, 1, 2]
algo: sac
absorbing: true
disc_every: 10
total_steps: 100000
