# Issue 16: Ant-v4 at the paper's budget, 5M TRPO steps, the package's defaults, seed 0: neither
# SAIL-b nor GAIL learns Ant in 1M steps (docs/results/mujoco), the paper's Ant runs are 5M
# (SAIL-b 4176.3, GAIL 1013.3). A 1M Ant run takes 9-17 minutes here, so 5M is about an hour.
#   sb3-sail benchmark --config benchmarks/mujoco/ant5m.yaml --out runs/ant5m --workers 1
total_steps: 5000000
tasks: [Ant-v4]
methods: [sail-b, gail]
seeds: [0]
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
