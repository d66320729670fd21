"""
The support estimate's calibration, old against new (issue 16): for each task's shipped
demonstrations (the paper's 4 trajectories, every 20th pair, subsampled with seed 0), sigma over
reward-model seeds 0-5, and the mean ``r_red`` of the pairs it was fitted on, of expert
trajectories it never saw (5th and 6th of the file), and of a uniform random policy's pairs
(10 episodes).

    python benchmarks/support_calibration.py --write benchmarks/results/support_calibration.md

``before 0.2``: one 20% split (one held-out trajectory), the median; ``0.2``: 4 folds, the 0.75
quantile (the defaults); and 4 folds at the 0.9 quantile, the alternative screened. Needs the
mujoco and box2d extras.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from sb3_sail import SAILReward, load_demos, resolve_env_id
from sb3_sail.experiments.checkpoint import atomic_text
from sb3_sail.rollouts import collect_demos

CALIBRATIONS = {
    "before 0.2": {"calibration_folds": 1, "calibration_quantile": 0.5},
    "0.2 (default)": {},
    "4 folds, 0.9 quantile": {"calibration_folds": 4, "calibration_quantile": 0.9},
}


def rows(task: str, seeds: int) -> list[str]:
    env = gym.make(resolve_env_id(task))
    full = load_demos(f"shipped:{task}")
    used = full.take(4 if task != "LunarLander" else 8).subsample(every=20 if task != "LunarLander" else 1, seed=0)
    unseen = full.select([len(used.lengths), len(used.lengths) + 1])
    env.action_space.seed(1)  # the random policy's actions, the same on every run of the script
    random = collect_demos(env, lambda obs: env.action_space.sample(), n_episodes=10, seed=1)
    out = []
    for name, kwargs in CALIBRATIONS.items():
        sigmas, levels = [], []
        for seed in range(seeds):
            model = SAILReward(env.observation_space, env.action_space, used, method="red", seed=seed, red_kwargs=kwargs)
            sigmas.append(model.sigma)
            levels.append([float(model.components(d.obs, d.acts)["r_red"].mean()) for d in (used, unseen, random)])
        level = np.mean(levels, axis=0)
        out.append(
            f"| {task} | {name} | {min(sigmas):.4g}-{max(sigmas):.4g} ({max(sigmas) / min(sigmas):.1f}x) "
            f"| {level[0]:.3f} | {level[1]:.3f} | {level[2]:.3f} |"
        )
        print(out[-1], flush=True)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tasks", nargs="+", default=["Hopper-v4", "Walker2d-v4", "HalfCheetah-v4", "LunarLander"])
    parser.add_argument("--seeds", type=int, default=6)
    parser.add_argument("--write", type=Path)
    args = parser.parse_args()
    th.set_num_threads(1)
    lines = [
        f"Made by `python benchmarks/support_calibration.py` (reward-model seeds 0-{args.seeds - 1}; "
        "LunarLander: 8 full episodes).",
        "",
        "| task | calibration | sigma over seeds | r_red, fitted pairs | r_red, unseen expert | r_red, random policy |",
        "|---|---|---|---|---|---|",
    ]
    print("\n".join(lines), flush=True)
    for task in args.tasks:
        lines += rows(task, args.seeds)
    if args.write:
        atomic_text(args.write, "\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
