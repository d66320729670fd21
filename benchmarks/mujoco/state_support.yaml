# The next candidate of issue 16: SAIL-b with a support of the expert's states alone
# (support_inputs: state), 1M steps, on the Hopper seeds whose exploration collapsed with the
# (state, action) support of 0.2 (seeds 2 and 3 of benchmarks/mujoco/remedy.yaml) and the others.
#   sb3-sail benchmark --config benchmarks/mujoco/state_support.yaml --out runs/mujoco-state --workers 2
total_steps: 1000000
tasks: [Hopper-v4]
methods: [sail-b]
seeds: [0, 1, 2, 3, 4]
reward_kwargs: {support_inputs: state}
# the discriminator schedule it ran with (the default before 0.3)
disc_rollouts: 1
bc_init: 0  # no cloned start (the default before 0.3)
raw_actions: false  # the reward saw the clipped actions (the default before 0.5)
