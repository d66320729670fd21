# SBX's CrossQ (JAX; half sb3-contrib's CPU time here) on SAIL-b's and GAIL's rewards, Hopper-v4, 100k steps, with a 2 x 256
# critic instead of the zoo's 2 x 2048 (which runs at 2 steps a second on a 2-core CPU,
# benchmarks/results/offpolicy_speed.md); otherwise the off-policy study's settings (absorbing
# states, the replay buffer relabelled, a discriminator step every 10 environment steps) and
# the zoo's CrossQ settings (learning rate 1e-3, 5k random steps, an actor update every 3):
#   sb3-sail benchmark --config benchmarks/studies/crossq_narrow.yaml --out runs/crossq-narrow --workers 3
#   sb3-sail report runs/crossq-narrow --out docs/results/offpolicy/crossq-narrow
# Newest stack only (pip install sbx-rl).
tasks: [Hopper-v4]
methods: [sail-b, gail]
seeds: [0, 1, 2]
algo: sbx-crossq
absorbing: true
train_freq: 10
total_steps: 100000
algo_kwargs:
  policy_kwargs:
    net_arch:
      pi: [256, 256]
      qf: [256, 256]
