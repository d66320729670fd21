# Issue 14: SAC on Hopper-v4 from the shipped demonstrations (4 trajectories, every 20th pair),
# SAIL-b against GAIL, both with DAC's absorbing states, rl-zoo's SAC settings, one seed and
# 100k steps: what two CPU cores afford in a session (SAC here: about 30-40 steps/s with
# other runs beside it). The issue's target is 3 seeds x 300k.
#   sb3-sail benchmark --config benchmarks/offpolicy/hopper_sac.yaml --out runs/offpolicy --workers 2
tasks: [Hopper-v4]
methods: [sail-b, gail]
seeds: [0]
algo: sac
absorbing: true
total_steps: 100000
