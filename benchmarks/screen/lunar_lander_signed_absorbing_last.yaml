# Issue 16, LunarLander: the signed reward sail-s with absorbing states that remember how the
# episode ended (absorbing_state 'last'). Without absorbing states sail-s stopped SAIL-b's
# hovering but its agents crashed instead (a crash ends the stream of per-step costs); with them,
# a crash ends in an absorbing state of its own, off the expert's support, which sail-s charges
# (-D) on every step to the time limit, where SAIL-b's reward could only pay it less. The
# package's LunarLander defaults, 3 seeds, 400k steps; lunar_lander_signed.yaml is the same
# without absorbing states, lunar_lander_absorbing_last.yaml the same with SAIL-b.
#   sb3-sail benchmark --config benchmarks/screen/lunar_lander_signed_absorbing_last.yaml --out runs/lunar-signed-as-last --workers 2
tasks: [LunarLander]
methods: [sail-s]
seeds: [0, 1, 2]
absorbing: true
reward_kwargs: {absorbing_state: last}
