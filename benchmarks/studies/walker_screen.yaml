# Issue 31's Walker2d screen: SAIL-b with the package's defaults, 8 seeds x 300k TRPO steps, on
# both sets of demonstrations, against the same with BCRegularizer's pull to the clone:
#   sb3-sail benchmark --config benchmarks/studies/walker_screen.yaml --set demos=shipped:Walker2d-v4/b --out runs/walker-screen-b
#   sb3-sail benchmark --config benchmarks/studies/walker_screen.yaml --set demos=shipped:Walker2d-v4 --out runs/walker-screen
# and each with --set pull_steps=10 bc_reg_decay=200000.
tasks: [Walker2d-v4]
methods: [sail-b]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 300000
