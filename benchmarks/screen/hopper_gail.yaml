# Screening: GAIL, the reference the trap detector is checked against.
tasks: [Hopper-v4]
seeds: [0, 1, 2, 3, 4, 5, 6, 7]
total_steps: 150000
final_episodes: 10
methods: [gail]
