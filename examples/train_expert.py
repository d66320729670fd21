"""
Train an expert policy for a MuJoCo task with rl-baselines3-zoo's TRPO hyperparameters.

    python examples/train_expert.py --env Hopper-v4 --out examples/experts/Hopper-v4

Checkpoints every 10 minutes (``--checkpoint-every``) into ``OUT/checkpoint`` and resumes from
there when started again with the same arguments, so it can run across sessions. Every 50k
steps (``--eval-every``) the policy is evaluated over 5 deterministic episodes and the best one
is kept in ``OUT/best``, which ``collect_demos.py`` uses:

    nohup python examples/train_expert.py --env Hopper-v4 --out examples/experts/Hopper-v4 --steps 3000000 &

``--algo sac`` or ``--algo tqc`` trains off-policy with the zoo's settings (Humanoid-v4), on one
environment; its checkpoints hold no replay buffer, so a resumed run first refills it with
``--refill`` steps of its policy:

    nohup python examples/train_expert.py --env Humanoid-v4 --algo sac --out examples/experts/Humanoid-v4-sac &
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch as th

from sb3_sail.experiments.experts import (
    EXPERT_HYPERPARAMS,
    OFFPOLICY_EXPERT_HYPERPARAMS,
    expert_folder,
    train_expert,
    train_offpolicy_expert,
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", required=True, choices=sorted(EXPERT_HYPERPARAMS))
    parser.add_argument("--algo", choices=["trpo", "sac", "tqc"], default="trpo")
    parser.add_argument(
        "--refill", type=int, default=10_000, help="off-policy: steps of the policy that refill a resumed run's buffer"
    )
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--steps", type=int, default=None, help="total environment steps (default: the zoo's budget)")
    parser.add_argument("--n-envs", type=int, default=8)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--checkpoint-every", type=float, default=600.0, help="seconds between checkpoints")
    parser.add_argument(
        "--eval-every", type=int, default=50_000, help="steps between evaluations that keep the best policy (0: none)"
    )
    parser.add_argument("--eval-episodes", type=int, default=5)
    parser.add_argument(
        "--net", default=None, help="hidden layers of the policy and value networks, e.g. 256,256 (default: SB3's 64,64)"
    )
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args()
    th.set_num_threads(1)
    if args.algo != "trpo":
        if args.env not in OFFPOLICY_EXPERT_HYPERPARAMS:
            parser.error(f"--algo {args.algo} has settings for {', '.join(OFFPOLICY_EXPERT_HYPERPARAMS)} only")
        expert = train_offpolicy_expert(
            args.env,
            args.out,
            args.steps,
            args.algo,
            args.seed,
            checkpoint_every_s=args.checkpoint_every,
            refill_steps=args.refill,
            progress_bar=not args.no_progress,
            eval_every=args.eval_every or None,
            eval_episodes=args.eval_episodes,
        )
        print(f"{args.env}: {expert.num_timesteps} steps; policy in {expert_folder(args.out)}")
        return
    model = train_expert(
        args.env,
        args.out,
        args.steps,
        args.n_envs,
        args.seed,
        checkpoint_every_s=args.checkpoint_every,
        progress_bar=not args.no_progress,
        eval_every=args.eval_every or None,
        eval_episodes=args.eval_episodes,
        policy_kwargs={"net_arch": [int(n) for n in args.net.split(",")]} if args.net else None,
    )
    print(f"{args.env}: {model.num_timesteps} steps; policy in {expert_folder(args.out)}")


if __name__ == "__main__":
    main()
