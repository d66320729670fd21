# Issue 14: SAC + SAIL-b (DAC's absorbing states) on Hopper-v4 from the shipped demonstrations,
# 300k steps, with one discriminator step every 10 environment steps (the schedule that costs
# 1.08x SAC's own wall time; DAC's, every step, costs 1.39x: benchmarks/results/overhead_sac.txt).
# A 300k run takes 2.0-2.5 hours here beside one other run (seed 2: about 2.7 h, beside several).
#   sb3-sail benchmark --config benchmarks/offpolicy/hopper_sac_300k.yaml --out runs/offpolicy300k --workers 2
tasks: [Hopper-v4]
methods: [sail-b]
seeds: [0, 1, 2]
algo: sac
absorbing: true
disc_every: 10
total_steps: 300000
