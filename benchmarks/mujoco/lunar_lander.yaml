# Issue 16, step 2 (last part): the defaults of 0.3 and 0.4 (discriminator schedule, cloned
# start; 0.4's noisy-action bound is for continuous actions only, so these runs are the same
# under both) on LunarLander, default and no-terminal, SAIL-b and SAIL, 3 seeds, 400k steps (as
# benchmarks/paper/lunar_lander_variants.yaml, whose runs are the reference).
#   sb3-sail benchmark --config benchmarks/mujoco/lunar_lander.yaml --out runs/lunar-calibration --workers 2
tasks: [LunarLander]
methods: [sail-b, sail]
variants: [default, no-terminal]
seeds: [0, 1, 2]
