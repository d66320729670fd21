"""
Cost of one call of the learned reward, as the wrappers make it each environment step.

Times ``SAILReward.__call__`` (the numpy copy of the networks, what a step uses) and
``SAILReward.components`` (torch) on 1 and 8 pairs, SAIL-b on Hopper-v4's shipped
demonstrations (200 pairs), one torch thread. Microseconds per call, best of ``--repeats``
timings of ``--number`` calls each:

    python benchmarks/reward_inference.py
"""

from __future__ import annotations

import argparse
import timeit
from collections.abc import Callable

import gymnasium as gym
import numpy as np
import torch as th

from sb3_sail import SAILReward, load_demos, resolve_env_id


def best(f: Callable[[], object], number: int, repeats: int) -> float:
    """:return: microseconds per call of ``f``, the best of ``repeats`` timings"""
    return min(timeit.repeat(f, number=number, repeat=repeats)) / number * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--method", default="sail-b")
    parser.add_argument("--number", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    th.set_num_threads(1)
    env = gym.make(resolve_env_id(args.env))
    demos = load_demos(f"shipped:{args.env}").take(4).subsample(every=20, seed=0)
    reward = SAILReward(env.observation_space, env.action_space, demos, args.method, seed=0)
    rng = np.random.default_rng(0)
    print(f"{args.env}, {args.method}: microseconds per call (best of {args.repeats} x {args.number})")
    print(f"{'pairs':>5} {'numpy (a step)':>15} {'torch':>8} {'torch / numpy':>14}")
    for n in (1, 8):
        obs = np.stack([env.observation_space.sample() for _ in range(n)]).astype(np.float64)
        acts = rng.uniform(env.action_space.low, env.action_space.high, size=(n, *env.action_space.shape))
        np.testing.assert_allclose(reward(obs, acts), reward.components(obs, acts)["reward"], rtol=2e-4, atol=1e-6)
        fast = best(lambda o=obs, a=acts: reward(o, a), args.number, args.repeats)
        slow = best(lambda o=obs, a=acts: reward.components(o, a), args.number, args.repeats)
        print(f"{n:>5} {fast:>15.1f} {slow:>8.1f} {slow / fast:>13.2f}x")


if __name__ == "__main__":
    main()
