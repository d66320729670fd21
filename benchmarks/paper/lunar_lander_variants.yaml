# The paper's LunarLander study (Table 2 and its appendix table): default, goal-terminal and
# no-terminal, with and without absorbing states where they apply. The default variant without
# absorbing states is lunar_lander.yaml; run both into the same folder to share those runs.
#   sb3-sail benchmark --config benchmarks/paper/lunar_lander_variants.yaml --out benchmarks/runs/lunar_lander --workers 2
tasks: [LunarLander]
methods: [bc, red, gail, gail-b, sail, sail-b]
seeds: [0, 1, 2]
variants: [default, goal-terminal, no-terminal]
absorbing: [false, true]
