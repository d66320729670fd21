title: 'Hopper-v4, 1M steps: SAIL-b with a support estimate of the states alone (support_inputs=state)'
intro: Archived from `benchmarks/runs/mujoco_state_support` at commit 71a7b6d.
setup:
  Hopper-v4: 'TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: one gradient step (the paper''s) every 3 iterations; no cloned start; environment return, deterministic policies'
