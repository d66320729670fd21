# Issue 16, LunarLander: does the signed reward sail-s (r_red * (1 - D) - D, sb3_sail.methods)
# stop the hovering that SAIL-b's positive reward pays for, where a landing ends the episode?
# The package's LunarLander defaults, 3 seeds, 400k steps, on the default variant (SAIL-b's same
# runs: docs/results/lunar_lander04) and on goal-terminal, where only a landing between the flags
# ends an episode (every method of the paper landed in 0 of 30 episodes there:
# docs/results/lunar_lander_study).
#   sb3-sail benchmark --config benchmarks/screen/lunar_lander_signed.yaml --out runs/lunar-signed --workers 2
tasks: [LunarLander]
methods: [sail-s]
variants: [default, goal-terminal]
seeds: [0, 1, 2]
