# lunar_lander_absorbing_last.yaml with Discriminator-Actor-Critic's data: one absorbing pair per
# terminated trajectory on both sides (absorbing_pairs 'once'), so the expert's padding is no
# longer most of the discriminator's expert data (71% with the padding to the time limit).
#   sb3-sail benchmark --config benchmarks/screen/lunar_lander_absorbing_last_once.yaml --out runs/lunar-as-last-once --workers 2
tasks: [LunarLander]
methods: [sail-b]
seeds: [0, 1, 2]
absorbing: true
reward_kwargs: {absorbing_state: last, absorbing_pairs: once}
