# Issue 16, step 2 (second part): the other MuJoCo tasks with the defaults of 0.3 (bc_init,
# disc_rollouts = n_g), SAIL-b against GAIL, 3 seeds, 1M TRPO steps (Reacher: the paper's 1M).
# Walker2d first, Ant (the slowest) last.
#   sb3-sail benchmark --config benchmarks/mujoco/tasks.yaml --out runs/mujoco03-tasks --workers 2
total_steps: 1000000
grids:
  - tasks: [Walker2d-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2]
  - tasks: [Reacher-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2]
  - tasks: [Ant-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2]
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
