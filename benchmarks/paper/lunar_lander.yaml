# The paper's Table 2 (default LunarLander): six methods, three seeds, 400k steps each,
# 10 heuristic demonstrations (full episodes).
#   sb3-sail benchmark --config benchmarks/paper/lunar_lander.yaml --out runs/bench-lunar --workers 2
# benchmarks/runs/lunar_lander holds runs made with --set rollouts=3 (the discriminator
# trained on every rollout since its last update: 3 gradient steps where the paper makes 1).
tasks: [LunarLander]
methods: [bc, red, gail, gail-b, sail, sail-b]
seeds: [0, 1, 2]
