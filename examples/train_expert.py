"""
Train an expert policy for a MuJoCo task with rl-baselines3-zoo's TRPO hyperparameters.

    python examples/train_expert.py --env Hopper-v4 --out experts/Hopper-v4

Checkpoints every 10 minutes (``--checkpoint-every``) into ``OUT/checkpoint`` and resumes from
there when started again with the same arguments, so it can run across sessions:

    nohup python examples/train_expert.py --env Hopper-v4 --out experts/Hopper-v4 --steps 3000000 &
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch as th

from sb3_sail.experts import EXPERT_HYPERPARAMS, train_expert


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", required=True, choices=sorted(EXPERT_HYPERPARAMS))
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--steps", type=int, default=None, help="total environment steps (default: the zoo's budget)")
    parser.add_argument("--n-envs", type=int, default=8)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--checkpoint-every", type=float, default=600.0, help="seconds between checkpoints")
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args()
    th.set_num_threads(1)
    model = train_expert(
        args.env, args.out, args.steps, args.n_envs, args.seed, checkpoint_every_s=args.checkpoint_every, progress_bar=not args.no_progress
    )
    print(f"{args.env}: {model.num_timesteps} steps; policy in {args.out / 'checkpoint'}")


if __name__ == "__main__":
    main()
