# Issue 16: does raw_actions (the reward sees the sampled actions, unclipped) keep SAIL-b's
# results where the experts act on their bounds often (Hopper 30% of the demonstrations' action
# components, HalfCheetah 51%, Walker2d 36%; Ant 0.3%)? SAIL-b, 1M TRPO steps, the seeds of the
# default runs in benchmarks/runs/mujoco03 and mujoco03_tasks. HalfCheetah first (fastest).
#   sb3-sail benchmark --config benchmarks/mujoco/raw_actions_tasks.yaml --out runs/raw-tasks --workers 2
total_steps: 1000000
raw_actions: true
grids:
  - tasks: [HalfCheetah-v4]
    methods: [sail-b]
    seeds: [0, 1, 2]
  - tasks: [Hopper-v4]
    methods: [sail-b]
    seeds: [0, 1, 2, 3, 4]
  - tasks: [Walker2d-v4]
    methods: [sail-b]
    seeds: [0, 1, 2]
  - tasks: [Reacher-v4]  # added after the others had run (its expert acts far inside its bounds)
    methods: [sail-b]
    seeds: [0, 1, 2]
