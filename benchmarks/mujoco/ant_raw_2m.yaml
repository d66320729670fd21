# Issue 16: does Ant-v4's SAIL-b (raw_actions, the 0.5 default) reach 0.9 of the expert when it
# gets more steps? The 1M runs of ant_raw_actions.yaml (archived in benchmarks/runs/ant_raw)
# resumed from their final checkpoints to 2M steps: their run folders copied, total_steps set
# to 2000000 in each spec.json and result.json removed, then
#   sb3-sail benchmark --config benchmarks/mujoco/ant_raw_2m.yaml --out runs/ant-raw-2m --workers 1
# (a fresh folder runs the same 2M steps from scratch, about 40 minutes a seed here).
total_steps: 2000000
tasks: [Ant-v4]
methods: [sail-b]
seeds: [0, 1, 2]
raw_actions: true
