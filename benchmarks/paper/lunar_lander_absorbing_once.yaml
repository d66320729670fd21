# Absorbing states with Discriminator-Actor-Critic's data: one absorbing pair per terminated
# trajectory for the discriminator and the support estimate, expert and agent alike, instead of
# padding the expert to the time limit (absorbing_pairs: time-limit, the default, which
# lunar_lander_variants.yaml uses). The episodes still run on to the time limit.
#   sb3-sail benchmark --config benchmarks/paper/lunar_lander_absorbing_once.yaml --out benchmarks/runs/lunar_lander_absorbing_once --workers 2
tasks: [LunarLander]
seeds: [0, 1, 2]
methods: [gail, gail-b, sail, sail-b]
variants: [default, goal-terminal]
absorbing: [true]
reward_kwargs: {absorbing_pairs: once}
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
