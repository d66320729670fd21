# Issue 31's screen: SAIL-b with the package's defaults on Hopper-v4 demonstrations recorded
# unclipped, 8 seeds x 300k TRPO steps, the expert's actions as recorded (the paper's code,
# 0.11's behaviour) against clipped to what the environment executed (0.12's default):
#   sb3-sail benchmark --config benchmarks/studies/robustness_screen.yaml --set expert_actions=recorded --out runs/screen-recorded
#   sb3-sail benchmark --config benchmarks/studies/robustness_screen.yaml --set expert_actions=executed --out runs/screen-executed
# with demos: shipped:Hopper-v4/unclipped (the package's expert) or shipped:Hopper-v4/b (a second one).
tasks: [Hopper-v4]
methods: [sail-b]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
demos: shipped:Hopper-v4/unclipped
total_steps: 300000
