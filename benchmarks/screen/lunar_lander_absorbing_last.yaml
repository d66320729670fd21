# Issue 16, LunarLander: does an absorbing state that remembers how the episode ended stop the
# hovering of SAIL-b (its positive reward pays every step of flight, and a landing ends the
# episode) without teaching a crash (DAC's single absorbing state [0, ..., 0, 1] pays a crash as a
# landing)? SAIL-b with the package's LunarLander defaults, 3 seeds, 400k steps, absorbing
# states with absorbing_state 'last'; lunar_lander_absorbing_zeros.yaml is the same with DAC's
# absorbing state, benchmarks/mujoco/lunar_lander.yaml's default runs (docs/results/lunar_lander04)
# the same without absorbing states.
#   sb3-sail benchmark --config benchmarks/screen/lunar_lander_absorbing_last.yaml --out runs/lunar-as-last --workers 2
tasks: [LunarLander]
methods: [sail-b]
seeds: [0, 1, 2]
absorbing: true
reward_kwargs: {absorbing_state: last}
