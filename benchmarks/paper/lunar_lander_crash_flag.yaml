# Not in the paper: the variants of lunar_lander_variants.yaml with a crash indicator in the
# observation (crash_flag, sb3_sail.experiments.lunar_lander.CrashFlag). gymnasium's observation cannot tell
# a lander that crashed and lies still from one that landed; on no-terminal and goal-terminal a
# crash no longer ends the episode, so the learned reward goes on paying for it. This grid checks
# whether that is what defeats the methods there. Evaluation is on gymnasium's LunarLander, with
# the flag in the observation only.
#   sb3-sail benchmark --config benchmarks/paper/lunar_lander_crash_flag.yaml --out benchmarks/runs/lunar_lander_crash_flag --workers 2
tasks: [LunarLander]
seeds: [0, 1, 2]
crash_flag: true
grids:
  - methods: [red, gail, gail-b, sail, sail-b]
    variants: [no-terminal]
  - methods: [gail, gail-b, sail, sail-b]
    variants: [goal-terminal]
