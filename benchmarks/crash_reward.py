"""
Does a LunarLander run's learned reward pay more for landing than for crashing? For each run's
best-policy reward snapshot, in the environment the run trained on (its variant, with absorbing
states if it used them): the learned reward of scripted "no-op" episodes, in which the lander
free-falls and crashes, against that of gymnasium's heuristic controller (the expert) on the
same seeds, which lands.

    python benchmarks/crash_reward.py benchmarks/runs/lunar_lander_study \
        --write benchmarks/results/lunar_lander_crash_reward.md

gymnasium's observation has no "crashed" feature: a lander that hit the ground upright and lies
still near the pad looks like one that landed there. In the default environment a crash ends
the episode, and with it the stream of reward; in no-terminal and goal-terminal it does not, and
with absorbing states the episode goes on in the absorbing state, whose reward is learned. The
table gives the learned return of both behaviours, undiscounted and discounted by the runs'
gamma (what TRPO maximises): where the crash earns as much as the landing, the shortcut of
crashing is what the agent finds.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import numpy as np

from sb3_sail import RunSpec
from sb3_sail.experiments.checkpoint import atomic_text
from sb3_sail.experiments.runner import training_env_maker
from sb3_sail.reward import SAILReward
from sb3_sail.rollouts import lunar_lander_heuristic

NO_OP = 0


Rollout = tuple[np.ndarray, np.ndarray, int | None]


def episodes(env: gym.Env, policy: Callable[[np.ndarray], int], n: int, seed: int) -> list[Rollout]:
    """:return: per episode: observations, actions, and the step at which the lander crashed (None: it did not)"""
    out = []
    for i in range(n):
        obs, _ = env.reset(seed=seed + i)
        observations, actions, crashed, done = [], [], None, False
        while not done:
            observations.append(obs)
            actions.append(policy(obs))
            obs, _, terminated, truncated, _ = env.step(actions[-1])
            done = terminated or truncated
            if crashed is None and env.unwrapped.game_over:
                crashed = len(observations)
        out.append((np.asarray(observations), np.asarray(actions), crashed))
    return out


def learned_returns(model: SAILReward, rollouts: list[Rollout], gamma: float) -> tuple[float, float]:
    """:return: the mean undiscounted and discounted return of the rollouts under the learned reward"""
    totals, discounted = [], []
    for obs, acts, _ in rollouts:
        rewards = model(obs, acts)
        totals.append(rewards.sum())
        discounted.append(np.sum(rewards * gamma ** np.arange(len(rewards))))
    return float(np.mean(totals)), float(np.mean(discounted))


def _shape(rollouts: list[Rollout]) -> str:
    """:return: mean length and how many crashed"""
    return f"{np.mean([len(o) for o, _, _ in rollouts]):.0f}, {sum(c is not None for _, _, c in rollouts)}/{len(rollouts)}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path, help="a benchmark folder with LunarLander runs")
    parser.add_argument("--episodes", type=int, default=5, help="episodes of each behaviour")
    parser.add_argument("--seed", type=int, default=100, help="seed of the first episode")
    parser.add_argument("--write", type=Path, default=None, help="also write the table to this file")
    args = parser.parse_args()

    rows, crash_steps = [], []
    for snapshot in sorted(args.root.glob("LunarLander*/*/seed_*/best/reward.pt")):
        run = snapshot.parent.parent
        if not (run / "result.json").exists():
            continue  # unfinished: its best snapshot may still change
        spec = RunSpec.from_dict(json.loads((run / "spec.json").read_text()))
        model = SAILReward.load(snapshot)
        env = training_env_maker(spec)()
        heuristic = lunar_lander_heuristic(env)

        # The heuristic reads gymnasium's 8 features, not the crash flag or the absorbing indicator.
        def expert(obs):
            return heuristic(obs[:8])  # noqa: B023 (called in this iteration only)

        crash = episodes(env, lambda obs: NO_OP, args.episodes, args.seed)
        land = episodes(env, expert, args.episodes, args.seed)
        env.close()
        crash_sum, crash_disc = learned_returns(model, crash, spec.gamma)
        land_sum, land_disc = learned_returns(model, land, spec.gamma)
        crash_steps = crash_steps or [c for _, _, c in crash]  # the same in every variant: same seeds and dynamics
        rows.append(
            f"| {run.relative_to(args.root)} | {_shape(crash)} | {_shape(land)} | {crash_sum:.1f} | {land_sum:.1f} | "
            f"{crash_disc:.1f} | {land_disc:.1f} | {crash_disc / land_disc:.2f} |"
        )
    lines = [
        f"Learned return of a crash and of a landing, per run (`python benchmarks/crash_reward.py {args.root}`): "
        f"{args.episodes} no-op episodes (the lander free-falls and crashes) and {args.episodes} episodes of gymnasium's "
        f"heuristic (it lands), seeds {args.seed}-{args.seed + args.episodes - 1}, in the environment the run trained on, "
        "under the run's best-policy reward snapshot (finished runs). Sum: the "
        "undiscounted learned return; disc.: discounted by the run's gamma. "
        f"The no-op lander crashes at steps {', '.join(map(str, crash_steps))}.",
        "",
        "| run | no-op: length, crashes | heuristic: length, crashes | no-op sum | "
        "heuristic sum | no-op disc. | heuristic disc. | disc. ratio no-op / heuristic |",
        "|---|---|---|---|---|---|---|---|",
    ]
    text = "\n".join(lines + rows) + "\n"
    print(text)
    if args.write:
        atomic_text(args.write, text)


if __name__ == "__main__":
    main()
