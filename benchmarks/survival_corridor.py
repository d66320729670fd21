"""
Survival bias in miniature (``sb3_sail.experiments.corridor``): where reaching the goal ends
the episode, which learned rewards make a PPO agent reach it, walk on to the time limit, or
crash? Each method on several seeds, the policy's deterministic episode after training (the
task is deterministic, so one episode says it all), and the learned reward it trained on.

    python benchmarks/survival_corridor.py --seeds 0 1 2 3 4 --write benchmarks/results/survival_corridor.md

Besides the package's methods, ``sail-s-product`` is the signed term weighted as a whole,
``r_red * (1 - 2D)``, the form ``sail-s`` was not given (see :mod:`sb3_sail.methods`). The
discriminator trains 5 epochs of batches of 64 on every rollout, so that it keeps up with a
task this small. Each finished (method, seed) is kept in the JSON beside the table, so a
stopped job goes on where it was.
"""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import DummyVecEnv

from sb3_sail import VecSAILWrapper
from sb3_sail.experiments.checkpoint import atomic_text, run_missing
from sb3_sail.experiments.corridor import CORRIDOR_ID, corridor_expert
from sb3_sail.methods import REWARD_METHODS, RewardMethod
from sb3_sail.rollouts import collect_demos

FAST_RED = {"epochs": 30, "target_arch": (64, 64), "predictor_arch": (64,), "output_dim": 32}


class ProductSigned(RewardMethod):
    """``r_red * (1 - 2D)``: the support estimate weights the cost of looking like the agent too."""

    def _combine(self, logits: Any, r_red: Any, backend: str) -> Any:
        return r_red * REWARD_METHODS["gail-s"]._combine(logits, None, backend)


REWARD_METHODS.setdefault(
    "sail-s-product", ProductSigned("sail-s-product", "SAIL-s (product)", True, "1 - D", signed=True, paper=False)
)
METHODS = ("gail", "gail-b", "sail", "sail-b", "gail-s", "sail-s", "sail-s-product")


def run(method: str, seed: int, steps: int) -> dict[str, Any]:
    """:return: the trained policy's episode (outcome, length) and its learned reward per step"""
    demos = collect_demos(gym.make(CORRIDOR_ID), corridor_expert, n_episodes=10, seed=0)
    venv = VecSAILWrapper(
        DummyVecEnv([lambda: gym.make(CORRIDOR_ID)] * 4),
        demos,
        method=method,
        red_kwargs=FAST_RED if REWARD_METHODS[method].uses_support else None,
        seed=seed,
    )
    model = PPO("MlpPolicy", venv, n_steps=128, seed=seed)
    model.learn(steps, callback=venv.callback(train_freq=1, epochs=5, batch_size=64))
    env = gym.make(CORRIDOR_ID)
    obs, _ = env.reset(seed=seed)
    terminated = truncated = False
    length, learned, info = 0, [], {}
    while not (terminated or truncated):
        action = int(model.predict(obs, deterministic=True)[0])
        learned.append(float(venv.reward_model(obs[None], np.array([action]))[0]))
        obs, _, terminated, truncated, info = env.step(action)
        length += 1
    outcome = info.get("outcome", "time limit") if terminated or truncated else "?"
    return {"outcome": outcome, "length": length, "learned_return": float(np.sum(learned))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS)
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--write", type=Path, required=True, help="the Markdown table (a JSON beside it keeps finished runs)")
    args = parser.parse_args()
    th.set_num_threads(1)
    jobs = {
        f"{method}/{seed}/{args.steps}": partial(run, method, seed, args.steps)
        for method in args.methods
        for seed in args.seeds
    }
    done = run_missing(args.write.with_suffix(".json"), jobs)
    command = f"python benchmarks/survival_corridor.py --seeds {' '.join(map(str, args.seeds))}"
    if tuple(args.methods) != METHODS:
        command += " --methods " + " ".join(args.methods)
    lines = [
        f"Made by `{command} --steps {args.steps} --write {args.write}`: "
        f"PPO, {args.steps} steps, 4 environments; the trained policy's deterministic episode on each seed "
        "(the goal is 6 steps away; the time limit is 60 steps).",
        "",
        "| method | reward | reached the goal | walked on to the time limit | crashed | learned return of the episode |",
        "|---|---|---|---|---|---|",
    ]
    for method in args.methods:
        runs = [done[f"{method}/{seed}/{args.steps}"] for seed in args.seeds]
        count = {o: sum(r["outcome"] == o for r in runs) for o in ("goal", "time limit", "crashed")}
        learned = [r["learned_return"] for r in runs]
        formula = "r_red * (1 - 2D)" if method == "sail-s-product" else REWARD_METHODS[method].formula
        lines.append(
            f"| {method} | `{formula}` | {count['goal']} of {len(runs)} | {count['time limit']} of {len(runs)} "
            f"| {count['crashed']} of {len(runs)} | {np.mean(learned):.2f} ± {np.std(learned):.2f} |"
        )
    atomic_text(args.write, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
