# Issue 31's done-when runs: SAIL-b against GAIL with the package's defaults, 1M TRPO steps, on
# the second demonstrators' sets (shipped:<task>/b, recorded unclipped). The shipped sets' runs
# of the same settings are docs/results/mujoco's. One task at a time:
#   sb3-sail benchmark --config benchmarks/studies/robustness.yaml --tasks Hopper-v4 --seeds 0 1 2 3 4 --set demos=shipped:Hopper-v4/b --out runs/robustness
#   sb3-sail benchmark --config benchmarks/studies/robustness.yaml --tasks Walker2d-v4 --set demos=shipped:Walker2d-v4/b --out runs/robustness
#   sb3-sail benchmark --config benchmarks/studies/robustness.yaml --tasks HalfCheetah-v4 --set demos=shipped:HalfCheetah-v4/b --out runs/robustness
# results.csv names these runs' demonstrations in its variant column (demos-b).
methods: [sail-b, gail]
seeds: [0, 1, 2]
total_steps: 1000000
