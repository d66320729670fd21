# SAIL-b and SAIL on LunarLander's three variants with BCRegularizer (bc_reg=10), 400k steps
# (docs/results/lunar_lander):
#   sb3-sail benchmark --config benchmarks/studies/lunar_lander.yaml --out runs/lunar_lander --workers 2
#   sb3-sail report runs/lunar_lander --out docs/results/lunar_lander
tasks: [LunarLander]
methods: [sail-b, sail]
variants: [default, no-terminal, goal-terminal]
seeds: [0, 1, 2]
pull_steps: 10
