# Issue 16, version 0.4: the one 1M-step run of benchmarks/mujoco/tasks.yaml and defaults03.yaml
# whose sigma the noisy-action bound changes (Walker2d-v4 seed 1: 638 -> 603); every other run
# there has the same sigma, reward and training under 0.4.
#   sb3-sail benchmark --config benchmarks/mujoco/bound04.yaml --out runs/mujoco04 --workers 1
total_steps: 1000000
tasks: [Walker2d-v4]
methods: [sail-b]
seeds: [1]
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
