# The paper's Table 2 (default LunarLander): six methods, three seeds, 400k steps each,
# 10 heuristic demonstrations (full episodes).
#   sb3-sail benchmark --config benchmarks/paper/lunar_lander.yaml --out benchmarks/runs/lunar_lander --workers 2
tasks: [LunarLander]
methods: [bc, red, gail, gail-b, sail, sail-b]
seeds: [0, 1, 2]
