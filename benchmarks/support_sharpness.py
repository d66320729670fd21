"""
How sharp the calibrated support is for each seed's subsample of the shipped Hopper-v4
demonstrations (issue 16's remaining trap): sigma, and the mean ``r_red`` of a random policy's
pairs, of the demonstrations' states with the initial policy's action noise (N(0, 1), clipped),
and of the expert's pairs from the four trajectories no run trains on; with the sigma of the
held-out calibration and the noisy-action bound that caps it (version 0.4).

    python benchmarks/support_sharpness.py --seeds 0 2 6 7 --write benchmarks/results/support_sharpness.md
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from sb3_sail import SAILReward, load_demos
from sb3_sail.experiments.checkpoint import atomic_text


def random_pairs(env: gym.Env, steps: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """:return: ``steps`` (observation, action) pairs of a uniform random policy"""
    env.action_space.seed(seed)
    obs, acts = [], []
    o, _ = env.reset(seed=seed)
    for _ in range(steps):
        a = env.action_space.sample()
        obs.append(o)
        acts.append(a)
        o, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            o, _ = env.reset()
    return np.asarray(obs, np.float32), np.asarray(acts, np.float32)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="Hopper-v4")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 2, 6, 7])
    parser.add_argument("--write", type=Path, help="also write the table to this Markdown file")
    args = parser.parse_args()
    th.set_num_threads(1)
    full = load_demos(f"shipped:{args.task}")
    env = gym.make(args.task)
    rand_obs, rand_acts = random_pairs(env, 3000, seed=0)
    unseen = full.select(range(4, full.n_trajectories))  # no run trains on these trajectories
    rng = np.random.default_rng(0)
    lines = [
        f"{args.task}, 4 trajectories subsampled every 20 with each seed's offsets, the default calibration:",
        "",
        "| seed | sigma | held-out calibration's sigma | noisy-action bound | r_red: random policy "
        "| demo states, N(0, 1) actions | unseen expert pairs |",
        "|---|---|---|---|---|---|---|",
    ]
    for seed in args.seeds:
        used = full.take(4).subsample(20, seed=seed)
        reward = SAILReward(env.observation_space, env.action_space, used, "sail-b", seed=seed)
        assert reward.red is not None
        calibration = reward.red.calibration
        noisy = np.clip(used.acts + rng.normal(size=used.acts.shape), env.action_space.low, env.action_space.high)

        def r_red(obs: np.ndarray, acts: np.ndarray, reward: SAILReward = reward) -> float:
            return float(reward.components(obs, acts.astype(np.float32))["r_red"].mean())

        row = (
            f"| {seed} | {reward.sigma:.0f} | {calibration.get('held_out_sigma', float('nan')):.0f} "
            f"| {calibration.get('noisy_action_bound', float('nan')):.0f} "
            f"| {r_red(rand_obs, rand_acts):.3f} | {r_red(used.obs, noisy):.3f} "
            f"| {r_red(unseen.obs, unseen.acts):.3f} |"
        )
        print(row, flush=True)
        lines.append(row)
    if args.write:
        atomic_text(args.write, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
