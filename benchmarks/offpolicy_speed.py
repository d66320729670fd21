"""
Speed of the off-policy algorithms SAIL trains with, on the environment's reward and on SAIL-b's, in one process.

SB3's SAC, sb3-contrib's CrossQ, SBX's SAC and SBX's CrossQ (JAX) on one environment, each on
the environment's own reward and with ``SAILReplayBuffer`` and ``SAILReplayCallback`` (SAIL-b,
a discriminator step every environment step, gradient penalty 10). The settings are
rl-baselines3-zoo's for MuJoCo: SAC with SB3's defaults; CrossQ with learning rate 1e-3, an
actor update every 3 critic updates, 2 x 256 actor and 2 x 2048 critic. Every run first takes
``--warmup`` steps (random actions to ``learning_starts``, then training, which also compiles
SBX's JAX functions) and then times ``--steps`` more, all of them training steps. The runs
alternate, ``--repeats`` times, and the fastest of each is kept, so a machine's drift hits all
alike. Prints steps per second (wall), CPU seconds per 1,000 steps (the process's, all threads),
each algorithm's ratio to SB3's SAC on the same reward, and SAIL-b's cost on each.

    python benchmarks/offpolicy_speed.py --env Hopper-v4 --steps 2000 --repeats 2
    python benchmarks/offpolicy_speed.py --algorithms "SBX SAC" "SBX CrossQ"

Needs the newest stack (sb3-contrib >= 2.6 for CrossQ) and ``pip install sbx-rl``; an
algorithm that is not installed is left out, saying so.
"""

from __future__ import annotations

import argparse
import importlib
import time
from typing import Any

import gymnasium as gym
import numpy as np
import torch as th

from sb3_sail import Demonstrations, SAILReplayBuffer, SAILReplayCallback, SAILReward, load_demos, resolve_env_id
from sb3_sail.demos.rollouts import collect_demos

_CROSSQ = dict(learning_rate=1e-3, policy_delay=3, policy_kwargs=dict(net_arch=dict(pi=[256, 256], qf=[2048, 2048])))
#: name: (module, class, settings beyond SB3's defaults)
ALGORITHMS: dict[str, tuple[str, str, dict[str, Any]]] = {
    "SB3 SAC": ("stable_baselines3", "SAC", {}),
    "sb3-contrib CrossQ": ("sb3_contrib", "CrossQ", _CROSSQ),
    "SBX SAC": ("sbx", "SAC", {}),
    "SBX CrossQ": ("sbx", "CrossQ", _CROSSQ),
}


def algorithm_class(name: str) -> Any:
    """:return: the class of ``ALGORITHMS[name]``, or ``None`` if it is not installed"""
    module, cls, _ = ALGORITHMS[name]
    try:
        return getattr(importlib.import_module(module), cls)
    except (ImportError, AttributeError):
        return None


def timed_run(
    name: str, env_id: str, demos: Demonstrations, sail: bool, warmup: int, steps: int, seed: int
) -> tuple[float, float]:
    """:return: wall and CPU seconds of ``steps`` training steps after ``warmup`` ones"""
    cls, (_, _, settings) = algorithm_class(name), ALGORITHMS[name]
    env = gym.make(env_id)
    kwargs: dict[str, Any] = dict(settings, learning_starts=min(1000, warmup // 2), seed=seed)
    callback = None
    if sail:
        reward = SAILReward(env.observation_space, env.action_space, demos, "sail-b", seed=seed,
                            disc_kwargs={"grad_penalty": 10.0})  # fmt: skip
        kwargs["replay_buffer_class"] = SAILReplayBuffer
        callback = SAILReplayCallback(reward)
    model = cls("MlpPolicy", env, **kwargs)
    model.learn(warmup, callback=callback)
    start, cpu = time.perf_counter(), time.process_time()
    model.learn(steps, callback=callback, reset_num_timesteps=False)
    return time.perf_counter() - start, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--steps", type=int, default=2000, help="timed steps per run")
    parser.add_argument("--warmup", type=int, default=1500, help="untimed steps first (learning_starts: half of them)")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--demos", default=None, help="demonstrations (default: the shipped ones of the task)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--algorithms", nargs="+", default=list(ALGORITHMS), choices=list(ALGORITHMS), metavar="NAME",
        help=f"which to time (default: all; SB3 SAC, the baseline, always): {', '.join(ALGORITHMS)}",
    )  # fmt: skip
    args = parser.parse_args()
    env_id = resolve_env_id(args.env)
    try:
        demos = load_demos(args.demos or f"shipped:{env_id}").take(4).subsample(20, seed=args.seed)
    except FileNotFoundError:
        env = gym.make(env_id)
        demos = collect_demos(env, lambda obs: env.action_space.sample(), 4, seed=args.seed)
    th.set_num_threads(1)  # torch's small networks gain nothing from more; JAX keeps its own setting
    wanted = {"SB3 SAC", *args.algorithms}
    names = [name for name in ALGORITHMS if name in wanted and algorithm_class(name) is not None]
    for name in sorted(wanted - set(names)):
        print(f"{name}: not installed, left out")
    print(f"{env_id}: {args.steps} timed training steps per run after {args.warmup}, best of {args.repeats}, torch threads=1")
    wall: dict[tuple[str, bool], float] = {}
    cpu: dict[tuple[str, bool], float] = {}
    for _ in range(args.repeats):
        for name in names:
            for sail in (False, True):
                started = time.perf_counter()
                w, c = timed_run(name, env_id, demos, sail, args.warmup, args.steps, args.seed)
                key = (name, sail)
                reward = "SAIL-b" if sail else "environment"
                total = time.perf_counter() - started
                print(
                    f"  {name}, {reward}: {args.steps / w:.0f} steps/s timed ({total:.0f} s with setup and warm-up)",
                    flush=True,
                )
                wall[key], cpu[key] = min(wall.get(key, np.inf), w), min(cpu.get(key, np.inf), c)
    print(
        "| algorithm | reward | steps/s | CPU s per 1k steps | wall vs SB3 SAC | CPU vs SB3 SAC "
        "| SAIL-b's cost (wall) | (CPU) |\n"
        "|---|---|---|---|---|---|---|---|"
    )
    for name in names:
        for sail in (False, True):
            key, base = (name, sail), ("SB3 SAC", sail)
            cost = f"{wall[key] / wall[(name, False)]:.2f}x | {cpu[key] / cpu[(name, False)]:.2f}x" if sail else "- | -"
            vs = f"{wall[base] / wall[key]:.2f}x faster | {cpu[base] / cpu[key]:.2f}x less" if base in wall else "- | -"
            print(
                f"| {name} | {'SAIL-b' if sail else 'environment'} | {args.steps / wall[key]:.0f} | "
                f"{1000 * cpu[key] / args.steps:.1f} | {vs} | {cost} |"
            )


if __name__ == "__main__":
    main()
