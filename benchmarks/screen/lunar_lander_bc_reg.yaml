# Issue 16, LunarLander: does BCRegularizer (10 cloning steps after each policy update,
# sb3_sail.bc_regularizer) keep the cloned start's landing through the adversarial phase in the
# runner, as it did in examples/lunar_lander.py? SAIL-b and SAIL, the package's LunarLander
# defaults otherwise, 3 seeds, 400k steps, the default and no-terminal variants; the same runs
# without it: docs/results/lunar_lander04.
#   sb3-sail benchmark --config benchmarks/screen/lunar_lander_bc_reg.yaml --out runs/lunar-bc-reg --workers 2
tasks: [LunarLander]
methods: [sail-b, sail]
variants: [default, no-terminal]
seeds: [0, 1, 2]
bc_reg: 10
