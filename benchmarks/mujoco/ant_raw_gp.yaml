# Issue 16: Ant-v4 with raw_actions, SAIL-b, plus a gradient penalty of 10 on the discriminator
# (the off-policy path's setting). Without it, seed 0 of benchmarks/mujoco/ant_raw_actions.yaml
# had the discriminator at 0.90-0.95 accuracy on agent pairs from 250k steps on and a mean reward
# of 0.05-0.09 (seeds 1 and 2, which learned: 0.70-0.75 and 0.20-0.25 by 1M).
#   sb3-sail benchmark --config benchmarks/mujoco/ant_raw_gp.yaml --out runs/ant-raw-gp --workers 1
total_steps: 1000000
tasks: [Ant-v4]
methods: [sail-b]
seeds: [0, 1, 2]
raw_actions: true
reward_kwargs:
  disc_kwargs:
    grad_penalty: 10.0
