# Issue 16, step 2 (second part): the other MuJoCo tasks with the defaults of 0.2, SAIL-b against
# GAIL, 3 seeds, 1M TRPO steps (Reacher: the paper's 1M). About 9-12 minutes a run here, two at a time.
#   sb3-sail benchmark --config benchmarks/mujoco/tasks.yaml --out runs/mujoco --workers 2
total_steps: 1000000
tasks: [Walker2d-v4, Ant-v4, Reacher-v4]
methods: [sail-b, gail]
seeds: [0, 1, 2]
