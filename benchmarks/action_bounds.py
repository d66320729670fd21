"""
How often a run's deterministic policy acts on the bounds of its action space, against the
expert's demonstrations: the share of action components at a bound (as executed, clipped),
the mean squared action, and the control cost where the task reports one (MuJoCo's
``info["reward_ctrl"]``).

    python benchmarks/action_bounds.py runs/ant5m/Ant-v4/sail-b/seed_0 --episodes 5

Needs the run's policy (``checkpoint/`` for ``final``, ``best/``), which git does not keep.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch as th

from sb3_sail import load_demos
from sb3_sail.experiments.runner import env_maker, load_run_policy, read_json
from sb3_sail.experiments.spec import RunSpec


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", help="a run folder of sb3-sail train / benchmark")
    parser.add_argument("--which", choices=("final", "best"), default="final")
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--seed", type=int, default=1000, help="seed of the first episode")
    args = parser.parse_args()
    th.set_num_threads(1)

    spec = RunSpec.from_dict(read_json(f"{args.run}/spec.json"))
    policy = load_run_policy(args.run, args.which)
    env = env_maker(spec)()
    low, high = env.unwrapped.action_space.low, env.unwrapped.action_space.high  # not UnclippedActions' wide space

    def on_bound(acts: np.ndarray) -> float:
        return float(((acts <= low + 1e-3) | (acts >= high - 1e-3)).mean())

    rows = []
    for episode in range(args.episodes):
        obs, _ = env.reset(seed=args.seed + episode)
        total, ctrl, acts = 0.0, 0.0, []
        while True:
            action = np.asarray(policy(obs))
            acts.append(np.clip(action, low, high))
            obs, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            ctrl += float(info.get("reward_ctrl", np.nan))
            if terminated or truncated:
                break
        executed = np.array(acts)
        rows.append((total, len(acts), ctrl, on_bound(executed), float((executed**2).sum(1).mean())))
        print(
            f"episode {episode}: return {total:.1f}, length {len(acts)}, control cost {ctrl:.1f}, "
            f"on a bound {rows[-1][3]:.3f}, mean |a|^2 {rows[-1][4]:.2f}"
        )
    table = np.array(rows)
    demos = np.clip(load_demos(spec.demos).acts, low, high)
    print(
        f"{spec.task} {spec.method} seed {spec.seed} ({args.which}, {args.episodes} episodes): "
        f"return {table[:, 0].mean():.1f}, "
        f"control cost {table[:, 2].mean():.1f}, on a bound {table[:, 3].mean():.3f}, mean |a|^2 {table[:, 4].mean():.2f}; "
        f"expert's demonstrations: on a bound {on_bound(demos):.3f}, mean |a|^2 {float((demos**2).sum(1).mean()):.2f}"
    )


if __name__ == "__main__":
    main()
