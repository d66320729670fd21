# The control of lunar_lander_absorbing_last.yaml: the same runs with DAC's absorbing state.
#   sb3-sail benchmark --config benchmarks/screen/lunar_lander_absorbing_zeros.yaml --out runs/lunar-as-zeros --workers 2
tasks: [LunarLander]
methods: [sail-b]
seeds: [0, 1, 2]
absorbing: true
