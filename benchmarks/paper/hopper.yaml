# The paper's Table 1 for Hopper-v4 at the budget this 2-core machine affords (1M of the
# paper's 3M steps): six methods, three seeds.
#   sb3-sail benchmark --config benchmarks/paper/hopper.yaml --out runs/bench-hopper --workers 2
# benchmarks/runs/hopper holds runs made with --set rollouts=3 (the discriminator trained
# on every rollout since its last update: 3 gradient steps where the paper makes 1).
tasks: [Hopper-v4]
methods: [bc, red, gail, gail-b, sail, sail-b]
seeds: [0, 1, 2]
total_steps: 1000000
sampled_actions: false  # the reward saw the clipped actions (the default before 0.5)
