"""
Does the adversarial phase undo LunarLander's cloned start because TRPO starts from an
untrained value function? The README example's setup (SAIL-b, the heuristic's 10
demonstrations, 8 environments, the paper's TRPO, 1000 cloning steps), its first steps only,
with the policy evaluated after cloning and every ``--eval-every`` steps; with
``--critic-warmup N`` the first N rollouts train the value function only (TRPO's ``target_kl``
is 0 there, so its line search keeps the policy as it is), then training goes on as usual;
with ``--bc-reg K`` each policy update is followed by K behavioural-cloning steps
(:class:`sb3_sail.BCRegularizer`, its defaults otherwise).

    python benchmarks/early_collapse.py --seeds 0 1 2 --critic-warmup 0 20 --write benchmarks/results/early_collapse.md

Each finished (warm-up, seed) is kept in the JSON beside the table, so a stopped job goes on
where it was.
"""

from __future__ import annotations

import argparse
from functools import partial
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th
from sb3_contrib import TRPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import SubprocVecEnv

from sb3_sail import BCRegularizer, VecSAILWrapper, lunar_lander_id, pretrain_policy
from sb3_sail.experiments.checkpoint import atomic_text, run_missing
from sb3_sail.experiments.hyperparams import paper_trpo_kwargs
from sb3_sail.rollouts import collect_demos, lunar_lander_heuristic


class CriticWarmup(BaseCallback):
    """The first ``rollouts`` policy updates keep the policy (``target_kl`` 0); the value function trains."""

    def __init__(self, rollouts: int, target_kl: float) -> None:
        super().__init__()
        self.rollouts, self.target_kl, self.seen = rollouts, target_kl, 0

    def _on_step(self) -> bool:
        return True

    def _on_rollout_end(self) -> None:
        self.seen += 1
        self.model.target_kl = 0.0 if self.seen <= self.rollouts else self.target_kl  # type: ignore[attr-defined]


class Evaluations(BaseCallback):
    """The deterministic policy's return on the environment's own reward every ``every`` steps."""

    def __init__(self, every: int, episodes: int, seed: int) -> None:
        super().__init__()
        self.every, self.episodes, self.seed = every, episodes, seed
        self.results: dict[int, list[float]] = {}

    def evaluate(self, step: int) -> None:
        env = Monitor(gym.make(lunar_lander_id()))
        env.reset(seed=self.seed + 1)
        returns, _ = evaluate_policy(self.model, env, self.episodes, deterministic=True, return_episode_rewards=True)
        self.results[step] = [float(r) for r in returns]

    def _on_step(self) -> bool:
        if self.num_timesteps % self.every < self.training_env.num_envs and self.num_timesteps not in self.results:
            self.evaluate(self.num_timesteps - self.num_timesteps % self.every)
        return True


def run(seed: int, warmup: int, bc_reg: int, steps: int, every: int, episodes: int) -> dict[str, Any]:
    expert_env = gym.make(lunar_lander_id())
    demos = collect_demos(expert_env, lunar_lander_heuristic(expert_env), 10, seed=seed + 10_000)
    venv = make_vec_env(lunar_lander_id(), n_envs=8, seed=seed, vec_env_cls=SubprocVecEnv)
    venv = VecSAILWrapper(venv, demos, method="sail-b", seed=seed)
    model = TRPO("MlpPolicy", venv, seed=seed, **paper_trpo_kwargs(8))
    pretrain_policy(model, demos, gradient_steps=1000, seed=seed)
    evaluations = Evaluations(every, episodes, seed)
    evaluations.init_callback(model)
    evaluations.evaluate(0)
    callbacks = [venv.callback(train_freq=3), evaluations, CriticWarmup(warmup, model.target_kl)]
    if bc_reg:
        callbacks.append(BCRegularizer(demos, gradient_steps=bc_reg, seed=seed))
    model.learn(steps, callback=callbacks)
    venv.close()
    return {str(step): returns for step, returns in sorted(evaluations.results.items())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--critic-warmup", type=int, nargs="+", default=[0, 20], help="rollouts of value function only")
    parser.add_argument("--bc-reg", type=int, nargs="+", default=[0], help="cloning steps after each update, 0: none")
    parser.add_argument("--steps", type=int, default=60_000)
    parser.add_argument("--eval-every", type=int, default=20_000)
    parser.add_argument("--eval-episodes", type=int, default=20)
    parser.add_argument("--write", type=Path, required=True, help="the Markdown table (a JSON beside it keeps finished runs)")
    args = parser.parse_args()
    th.set_num_threads(1)

    def key(warmup: int, bc_reg: int, seed: int) -> str:
        return f"{warmup}/{seed}" if bc_reg == 0 else f"{warmup}/bc{bc_reg}/{seed}"  # the first runs had no --bc-reg

    settings = [(warmup, bc_reg) for warmup in args.critic_warmup for bc_reg in args.bc_reg]
    jobs = {
        key(warmup, bc_reg, seed): partial(run, seed, warmup, bc_reg, args.steps, args.eval_every, args.eval_episodes)
        for warmup, bc_reg in settings
        for seed in args.seeds
    }
    done = run_missing(
        args.write.with_suffix(".json"), jobs, show=lambda runs: {s: round(float(np.mean(r)), 1) for s, r in runs.items()}
    )
    steps = sorted({int(s) for runs in done.values() for s in runs})
    lines = [
        f"Made by `python benchmarks/early_collapse.py --seeds {' '.join(map(str, args.seeds))} --critic-warmup "
        f"{' '.join(map(str, args.critic_warmup))} --bc-reg {' '.join(map(str, args.bc_reg))} "
        f"--steps {args.steps} --eval-every {args.eval_every} "
        f"--eval-episodes {args.eval_episodes} --write {args.write}`: SAIL-b, the README example's setup, the "
        f"deterministic policy's return over {args.eval_episodes} episodes (share landed, return >= 200) after cloning "
        "(step 0) and during training.",
        "",
        "| critic warm-up (rollouts) | cloning steps per update | seed | " + " | ".join(f"step {s}" for s in steps) + " |",
        "|---|---|---|" + "---|" * len(steps),
    ]
    for warmup, bc_reg in settings:
        for seed in args.seeds:
            runs = done[key(warmup, bc_reg, seed)]
            cells = [
                f"{np.mean(runs[str(s)]):.1f} ({np.mean(np.asarray(runs[str(s)]) >= 200):.0%})" if str(s) in runs else ""
                for s in steps
            ]
            lines.append(f"| {warmup} | {bc_reg} | {seed} | " + " | ".join(cells) + " |")
    atomic_text(args.write, "\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
