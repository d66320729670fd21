"""
Does a run's learned reward tell a crash from a landing? For LunarLander runs: the learned
reward (and its parts: the discriminator's logit, the support estimate r_red) of each run's
best-policy reward snapshot, on the expert's pairs and on scripted "no-op" episodes in the
no-terminal variant, where the lander free-falls, crashes and then lies still until the time
limit.

    python benchmarks/crash_reward.py benchmarks/runs/lunar_lander_study --write benchmarks/results/lunar_lander_crash_reward.md

gymnasium's observation has no "crashed" feature: a lander that hit the ground upright and lies
still near the pad looks like one that landed there. Where only termination tells them apart
(default), a crash ends the stream of reward; where it does not (no-terminal, goal-terminal),
a reward that pays for lying still pays for crashing. The table shows how much.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

import gymnasium as gym
import numpy as np

from sb3_sail import load_demos
from sb3_sail.lunar_lander import variant_id
from sb3_sail.reward import SAILReward
from sb3_sail.rollouts import lunar_lander_heuristic

NO_OP = 0


def no_terminal_episodes(n: int, heuristic: bool, seed: int = 100) -> list[tuple[np.ndarray, np.ndarray, int | None]]:
    """
    :param heuristic: gymnasium's heuristic controller (the expert) instead of no-op
    :return: per 1000-step episode of no-terminal LunarLander: observations, actions, the step of the crash (or None)
    """
    env = gym.make(variant_id("no-terminal"))
    policy = lunar_lander_heuristic(env) if heuristic else (lambda obs: NO_OP)
    episodes = []
    for i in range(n):
        obs, _ = env.reset(seed=seed + i)
        observations, actions, crashed, truncated = [], [], None, False
        while not truncated:
            observations.append(obs)
            actions.append(policy(obs))
            obs, _, _, truncated, _ = env.step(actions[-1])
            if crashed is None and env.unwrapped.game_over:
                crashed = len(observations)
        episodes.append((np.asarray(observations), np.asarray(actions), crashed))
    env.close()
    return episodes


def _mean_rewards(model: SAILReward, obs: np.ndarray, acts: np.ndarray) -> float:
    return float(np.mean(model(obs, acts)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path, help="a benchmark folder with LunarLander runs")
    parser.add_argument("--episodes", type=int, default=5, help="no-op episodes")
    parser.add_argument("--write", type=Path, default=None, help="also write the table to this file")
    args = parser.parse_args()

    episodes = no_terminal_episodes(args.episodes, heuristic=False)
    landings = no_terminal_episodes(args.episodes, heuristic=True)
    crashes = [c for _, _, c in episodes if c is not None]
    lines = [
        f"Learned reward per step, best-policy snapshot of each run (`python benchmarks/crash_reward.py {args.root}`). "
        f"No-op episodes: {args.episodes} scripted episodes of no-terminal LunarLander, {len(crashes)} of which crash "
        f"(at step {min(crashes)}-{max(crashes)}), then lie still to step 1000; expert: gymnasium's heuristic in the same "
        f"episodes (same seeds), which lands ({sum(c is None for _, _, c in landings)} of {args.episodes} without a crash) and then waits "
        "to step 1000. Sums over the 1000 steps are what a no-terminal run's return would be.",
        "",
        "| run | expert pairs | expert's last 10 pairs | no-op, before the crash | no-op, after the crash | no-op episode (sum) | heuristic episode (sum) |",
        "|---|---|---|---|---|---|---|",
    ]
    for snapshot in sorted(args.root.glob("LunarLander*/*/seed_*/best/reward.pt")):
        run = snapshot.parent.parent
        spec = json.loads((run / "spec.json").read_text())
        if spec.get("absorbing") or spec["method"] == "bc":
            continue  # absorbing-state models take one more feature; BC has no reward
        model = SAILReward.load(snapshot)
        demos = load_demos(spec["demos"]).take(spec["n_trajectories"])
        ends = np.cumsum(demos.lengths)
        last = np.concatenate([np.arange(end - 10, end) for end in ends])
        before, after, total = [], [], []
        for obs, acts, crashed in episodes:
            rewards = model(obs, acts)
            cut = crashed if crashed is not None else len(obs)
            before.append(rewards[:cut].mean())
            after.append(rewards[cut:].mean() if cut < len(obs) else np.nan)
            total.append(rewards.sum())
        expert_total = np.mean([model(obs, acts).sum() for obs, acts, _ in landings])
        lines.append(
            f"| {run.relative_to(args.root)} | {_mean_rewards(model, demos.obs, demos.acts):.3f} | "
            f"{_mean_rewards(model, demos.obs[last], demos.acts[last]):.3f} | {np.mean(before):.3f} | "
            f"{np.nanmean(after):.3f} | {np.mean(total):.0f} | {expert_total:.0f} |"
        )
    text = "\n".join(lines) + "\n"
    print(text)
    if args.write:
        tmp = args.write.with_suffix(".tmp")
        tmp.write_text(text)
        os.replace(tmp, args.write)


if __name__ == "__main__":
    main()
