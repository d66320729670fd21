# Issue 16: Ant-v4, SAIL-b with the reward seeing the policy's sampled actions before SB3 clips
# them (raw_actions, as the paper's OpenAI baselines code), 1M TRPO steps, seeds 0-2, against
# the default runs of benchmarks/mujoco/tasks.yaml (archived in benchmarks/runs/mujoco03_tasks).
# The default imitators' deterministic actions end on a bound in about half their components.
#   sb3-sail benchmark --config benchmarks/mujoco/ant_raw_actions.yaml --out runs/ant-raw --workers 2
total_steps: 1000000
tasks: [Ant-v4]
methods: [sail-b]
seeds: [0, 1, 2]
raw_actions: true
