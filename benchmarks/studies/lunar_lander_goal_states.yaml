# The paper's goal-state figure (its Fig. 3b): the learned reward of each action at the expert's goal
# states, for SAIL, SAIL-b and GAIL, from one run each with the LunarLander study's settings
# (docs/results/lunar_lander, whose goal_rewards.csv holds the values and whose report draws them;
# its runs are not these):
#   sb3-sail benchmark --config benchmarks/studies/lunar_lander_goal_states.yaml --out runs/lunar_lander_goal --workers 1
#   sb3-sail report runs/lunar_lander_goal --out runs/lunar_lander_goal/report
#   cp runs/lunar_lander_goal/report/goal_rewards.csv docs/results/lunar_lander/ && sb3-sail report docs/results/lunar_lander
tasks: [LunarLander]
methods: [sail-b, sail, gail]
variants: [default]
seeds: [0]
pull_steps: 10
