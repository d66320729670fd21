"""
SAC on the environment's own reward: the reference for the off-policy imitation runs.

Same settings as ``sb3-sail benchmark ... --set algo=sac`` (rl-zoo's, from
``sb3_sail.experiments.hyperparams.off_policy_kwargs``, one environment, seed as given), same
evaluations (5 deterministic episodes every ``--steps / 20`` steps with the runner's seeds, 50
episodes of the final policy), so SAC's own return, and how much it swings from one evaluation
to the next, are known at the budget the imitation runs get. Writes ``result.json`` (with the
runner's ``final`` and ``curve`` fields) atomically at the end; a checkpoint with the replay
buffer every 10 minutes, from which the same command resumes.

    python benchmarks/sac_env_reward.py --env Hopper-v4 --steps 100000 --seed 0 --out runs/sac_env/Hopper-v4/seed_0
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import SAC
from stable_baselines3.common.env_util import make_vec_env

from sb3_sail.experiments.checkpoint import RunCheckpointCallback, atomic_json, learn_remaining, resume_or_create
from sb3_sail.experiments.evaluation import EvalCurveCallback, evaluate, model_policy
from sb3_sail.experiments.hyperparams import off_policy_kwargs
from sb3_sail.experiments.runner import CURVE_SEED, FINAL_SEED

BUFFER = "replay_buffer.pkl"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True, help="the run's folder")
    args = parser.parse_args()
    th.set_num_threads(1)
    checkpoint = args.out / "checkpoint"
    if (args.out / "result.json").exists():
        print(f"{args.out}: finished")
        return
    env = make_vec_env(args.env, n_envs=1, seed=args.seed)
    kwargs = off_policy_kwargs("sac", args.steps)
    model, state = resume_or_create(
        checkpoint, SAC, env, lambda: SAC("MlpPolicy", env, seed=args.seed, device="cpu", verbose=0, **kwargs)
    )
    state = state or {"curve": []}
    if (checkpoint / BUFFER).exists() and model.num_timesteps:
        model.load_replay_buffer(checkpoint / BUFFER)
        print(f"resuming from {model.num_timesteps} steps")
    curve = EvalCurveCallback(
        lambda: gym.make(args.env), args.steps // 20, 5, CURVE_SEED + args.seed, curve=state["curve"], verbose=1
    )
    saves = RunCheckpointCallback(
        checkpoint, 600.0, extra=lambda folder: model.save_replay_buffer(folder / BUFFER), state=lambda: {"curve": curve.curve}
    )
    learn_remaining(model, args.steps, [curve, saves], progress_bar=False)
    returns = evaluate(lambda: gym.make(args.env), model_policy(model), 50, FINAL_SEED + args.seed)
    result = {
        "env_id": args.env,
        "seed": args.seed,
        "steps": int(model.num_timesteps),
        "algo_kwargs": {key: repr(value) for key, value in kwargs.items()},
        "final": {"mean": float(np.mean(returns)), "std": float(np.std(returns)), "returns": returns.tolist()},
        "curve": curve.curve,
    }
    atomic_json(args.out / "result.json", result)
    print(f"{args.env} seed {args.seed}: final {result['final']['mean']:.1f} ± {result['final']['std']:.1f}")


if __name__ == "__main__":
    main()
