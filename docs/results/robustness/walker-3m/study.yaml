title: SAIL-b and GAIL on Walker2d's second set at the paper's 3M steps
intro: 'Issue 31''s protocol stops at 1M steps, where SAIL-b''s mean on Walker2d''s second set (`shipped:Walker2d-v4/b`) is 0.895 over 3 seeds ([both-sets](../both-sets/README.md)), under the 0.9 asked for, and GAIL''s 0.68. The paper''s budget for Walker2d is 3M steps; the same three seeds with the same defaults, run there: SAIL-b at commit a542d11, `sb3-sail benchmark --config benchmarks/studies/robustness.yaml --tasks Walker2d-v4 --methods sail-b --seeds 0 1 2 --set demos=shipped:Walker2d-v4/b --steps 3000000 --workers 3 --out runs/walker-3m` (44 minutes a run, three side by side on 2 cores), and GAIL at commit 7723b60, the same command with `--methods gail` (59-60 minutes a run, three side by side, the machine shared with other runs for part of it); then `sb3-sail report runs/walker-3m --out docs/results/robustness/walker-3m` (`--add` for GAIL''s).


  - **SAIL-b**: final policies 0.99, 1.00 and 0.89 of the demonstrator, mean 0.96. Seed 2, the slow learner of the 1M runs, passed 0.8 at 450k steps and stayed at 0.7-0.92 but for two falls (to 0.42 at 1.65M steps, to 0.30 at 2.85M), ending at 0.89.

  - **GAIL**: 0.88, 0.99 and 0.98, mean 0.95. Seeds 1 and 2, which ended the 1M runs at 0.57 and 0.46, first evaluated above 0.9 of the demonstrator at 1.2M and 1.35M steps.

  - At the paper''s budget both methods reach the demonstrator on this set (means 0.96 and 0.95, intervals [0.89, 1.00] and [0.88, 0.99]): SAIL-b''s lead at 1M is one of speed.

  - GAIL''s seed 1 carries a † for the return condition of its collapse monitor, which spoke at 366,592 steps (the training return had fallen from a best of 1457 to 742 over 20 episodes, 48% of its gain kept), on a run that ended at 0.99. It spoke before the run had learned (its best training return so far was 0.32 of the demonstrator''s): the first MuJoCo run ending above 0.9 that it has spoken on (the guide''s replay found 3 such runs of 83, all LunarLander).


  The evaluations here come every 150k steps (a twentieth of the budget), so this curve''s points do not coincide with the 1M runs''.'
setup:
  Walker2d-v4-demos-b: '- SAIL-b: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); the reward sees the agent''s sampled actions, unclipped (raw_actions), and the expert''s clipped, as executed; discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies

    - GAIL: TRPO, 4 expert trajectories subsampled every 20 (200 pairs); discriminator: 3 gradient steps every 3 iterations; policy cloned first (1000 steps); environment return, deterministic policies'
