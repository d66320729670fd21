"""
Record expert demonstrations in sb3-sail's ``.npz`` format, with metadata.

    python examples/collect_demos.py --env LunarLander --out sb3_sail/data/demos/LunarLander.npz
    python examples/collect_demos.py --env Hopper-v4 --expert examples/experts/Hopper-v4 \
        --out sb3_sail/data/demos/Hopper-v4.npz

LunarLander uses gymnasium's built-in heuristic controller; MuJoCo tasks use an expert trained
by ``examples/train_expert.py``. The expert is first evaluated over ``--eval-episodes``
deterministic episodes (their mean and std go into the metadata), then ``--episodes``
episodes are recorded with another seed.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

import gymnasium as gym
import numpy as np

from sb3_sail import resolve_env_id
from sb3_sail.demos.rollouts import collect_demos, lunar_lander_heuristic


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", required=True)
    parser.add_argument("--expert", type=Path, default=None, help="folder of examples/train_expert.py (MuJoCo tasks)")
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--eval-episodes", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--store-every",
        type=int,
        default=1,
        help="store every N-th pair only (for files too large in full, e.g. Humanoid's 80 trajectories)",
    )
    parser.add_argument(
        "--unclipped",
        action="store_true",
        help="record the policy's action before SB3 clips it to the bounds, as the paper's code did "
        "(the environment still executes the clipped action)",
    )
    parser.add_argument("--note", default=None, help="a caveat to store in the metadata (e.g. an expert that falls)")
    args = parser.parse_args()

    env_id = resolve_env_id(args.env)
    env = gym.make(env_id)
    extra: dict[str, str] = {}
    if env_id.startswith("LunarLander"):
        policy, source = lunar_lander_heuristic(env), "gymnasium.envs.box2d.lunar_lander.heuristic"
    elif args.expert is not None:
        from sb3_sail import UnclippedActions
        from sb3_sail.experiments.experts import expert_folder, load_expert

        policy = load_expert(args.expert, env_id, clip=not args.unclipped)
        folder = expert_folder(args.expert)
        state = json.loads((folder / "state.json").read_text())
        from sb3_contrib import TRPO

        net = TRPO.load(folder / "model.zip", device="cpu").policy_kwargs.get("net_arch")
        settings = "rl-baselines3-zoo hyperparameters" + (f", net_arch {net}" if net else "")
        source = f"TRPO ({settings}), examples/train_expert.py"
        if args.unclipped:  # the environment clips what it executes; the recorded action is the policy's
            env = UnclippedActions(env)
            extra["actions"] = "unclipped: the policy's deterministic action before SB3 clips it"
        extra["expert_budget"] = f"{state['num_timesteps']:,} steps" + (" (best evaluation)" if folder.name == "best" else "")
    else:
        parser.error(f"{env_id} needs --expert")

    evaluation = collect_demos(env, policy, args.eval_episodes, seed=args.seed + 1000)
    demos = collect_demos(
        env,
        policy,
        args.episodes,
        seed=args.seed,
        metadata={
            "expert": source,
            "expert_eval_episodes": args.eval_episodes,
            "expert_return_mean": float(np.mean(evaluation.returns)),
            "expert_return_std": float(np.std(evaluation.returns)),
            "expert_episode_length_mean": float(np.mean(evaluation.lengths)),
            **extra,
            **({"note": args.note} if args.note else {}),
        },
    )
    # Kept before subsampling, which shortens the stored trajectories.
    demos = dataclasses.replace(demos, metadata={**demos.metadata, "episode_lengths": demos.lengths.tolist()})
    if args.store_every > 1:
        # The paper's protocol keeps every 20th pair: store just that, and say so in the metadata.
        demos = demos.subsample(args.store_every, seed=args.seed)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    demos.save(args.out)
    print(
        f"{env_id}: {demos.n_trajectories} episodes, {len(demos)} pairs -> {args.out}\n"
        f"expert return over {args.eval_episodes} episodes: "
        f"{np.mean(evaluation.returns):.1f} ± {np.std(evaluation.returns):.1f} "
        f"({np.mean(evaluation.lengths):.0f} steps on average); "
        f"recorded episodes: {np.mean(demos.returns):.1f} ± {np.std(demos.returns):.1f}, "
        f"{np.mean(demos.metadata['episode_lengths']):.0f} steps on average"
    )


if __name__ == "__main__":
    main()
