# The paper's LunarLander study (Table 2 and its appendix table): GAIL, GAIL-b, SAIL and SAIL-b
# on the default, goal-terminal and no-terminal variants, with absorbing states where they apply
# (default, goal-terminal); BC and RED on default and no-terminal (BC never steps the
# environment, so its no-terminal row is its default run). Its default runs without absorbing
# states are those of lunar_lander.yaml, which can share its folder.
#   sb3-sail benchmark --config benchmarks/paper/lunar_lander_variants.yaml --out benchmarks/runs/lunar_lander_study --workers 2
tasks: [LunarLander]
seeds: [0, 1, 2]
grids:
  - methods: [bc, red, gail, gail-b, sail, sail-b]
    variants: [default, no-terminal]
  - methods: [gail, gail-b, sail, sail-b]
    variants: [goal-terminal]
  - methods: [gail, gail-b, sail, sail-b]
    variants: [default, goal-terminal]
    absorbing: [true]
