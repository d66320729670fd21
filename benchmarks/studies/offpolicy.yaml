# SAC with SAIL-b (absorbing states, the replay buffer relabelled) on Hopper-v4, 300k steps, a
# discriminator step every 10 environment steps (docs/results/offpolicy):
#   sb3-sail benchmark --config benchmarks/studies/offpolicy.yaml --out runs/offpolicy --workers 2
#   sb3-sail report runs/offpolicy --out docs/results/offpolicy
tasks: [Hopper-v4]
methods: [sail-b]
seeds: [0, 1, 2]
algo: sac
absorbing: true
train_freq: 10
total_steps: 300000
