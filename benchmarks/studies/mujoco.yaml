# SAIL-b against GAIL on the MuJoCo tasks with the package's defaults, 1M TRPO steps
# (docs/results/mujoco):
#   sb3-sail benchmark --config benchmarks/studies/mujoco.yaml --out runs/mujoco --workers 2
#   sb3-sail report runs/mujoco --out docs/results/mujoco
total_steps: 1000000
grids:
  - tasks: [Hopper-v4, Walker2d-v4, HalfCheetah-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2, 3, 4, 5, 6, 7]
  - tasks: [Reacher-v4, Ant-v4]
    methods: [sail-b, gail]
    seeds: [0, 1, 2]
