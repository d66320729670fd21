"""
Wall-time cost of the SAIL-b reward against plain TRPO (or SAC), in one process.

Trains sb3-contrib TRPO with the paper's settings for the same number of steps on the
environment's own reward and with SAIL-b, with 1 environment and with 8 vectorised ones, and
prints steps per second for each and the ratio of wall times (and of the process's CPU times,
which other jobs on the machine disturb less). With ``--algo sac``: SB3's SAC (rl-zoo's
settings, 1 environment, training from step 1000) on the environment's reward against SAC
with ``SAILReplayBuffer`` and ``SAILReplayCallback`` as the runner makes them (the reward of
each sampled batch, absorbing states and a gradient penalty as DAC, a discriminator step every
``--disc-every`` environment steps). The reward's cost (support-estimator fit,
inference, discriminator updates) is all inside the timed ``learn`` calls; the
demonstrations only need the right shapes, so when no demonstrations file is given they are
4 x 1000 pairs recorded from a random policy (the paper's amount, subsampled every 20).
``--rewards batch step`` times TRPO both ways ``SAILCallback`` can reward a rollout: in one
batch at its end (its default) and step by step, as the wrapper does without the callback.

    python benchmarks/overhead.py --env Hopper-v4 --steps 30000
    python benchmarks/overhead.py --env Hopper-v4 --steps 61440 --repeats 2 --rewards batch step
    python benchmarks/overhead.py --env Hopper-v4 --steps 5000 --algo sac --disc-every 1 10
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import torch as th
from sb3_contrib import TRPO
from stable_baselines3 import SAC
from stable_baselines3.common.env_util import make_vec_env

from sb3_sail import (
    AbsorbingIndicatorWrapper,
    Demonstrations,
    SAILReplayBuffer,
    SAILReplayCallback,
    SAILReward,
    VecSAILWrapper,
    load_demos,
    resolve_env_id,
)
from sb3_sail.demos.rollouts import collect_demos
from sb3_sail.experiments.hyperparams import off_policy_kwargs, paper_trpo_kwargs
from sb3_sail.recipe import replay_reward_kwargs


def timed_run(
    env_id: str,
    n_envs: int,
    steps: int,
    demos,
    sail: bool,
    seed: int,
    algo: str = "trpo",
    disc_every: int = 1,
    batch_rewards: bool = True,
) -> tuple[float, float, float]:
    """:return: seconds to set the reward up (the support estimator's one-off fit), wall and CPU seconds of ``learn``"""
    # off-policy SAIL-b as the runner makes it: DAC's absorbing states and gradient penalty
    absorbing = sail and algo == "sac"
    venv = make_vec_env(env_id, n_envs=n_envs, seed=seed, wrapper_class=AbsorbingIndicatorWrapper if absorbing else None)
    callback = None
    start = time.perf_counter()
    if sail and algo == "sac":
        limit = venv.get_attr("spec")[0].max_episode_steps
        reward_kwargs = replay_reward_kwargs("sail-b", {"absorbing": True})
        spaces = venv.observation_space, venv.action_space
        reward = SAILReward(*spaces, demos, "sail-b", seed=seed, max_episode_steps=limit, **reward_kwargs)
        callback = SAILReplayCallback(reward, train_freq=disc_every)
    elif sail:
        venv = VecSAILWrapper(venv, demos, method="sail-b", seed=seed)
        callback = venv.callback(batch_rewards=batch_rewards)
    setup = time.perf_counter() - start
    if algo == "sac":
        kwargs = {**off_policy_kwargs("sac", steps), "learning_starts": 1000}
        if sail:
            kwargs.update(replay_buffer_class=SAILReplayBuffer, replay_buffer_kwargs={"absorbing": True})
        model = SAC("MlpPolicy", venv, seed=seed, **kwargs)
    else:
        model = TRPO("MlpPolicy", venv, seed=seed, **paper_trpo_kwargs(n_envs))
    start, cpu = time.perf_counter(), time.process_time()
    model.learn(steps, callback=callback)
    learn, cpu = time.perf_counter() - start, time.process_time() - cpu
    venv.close()
    return setup, learn, cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="Hopper-v4")
    parser.add_argument("--steps", type=int, default=30_000)
    parser.add_argument("--demos", default=None, help="demonstrations .npz (default: 4 random-policy trajectories)")
    parser.add_argument("--repeats", type=int, default=1, help="alternate the runs this many times, report the best")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--algo", choices=("trpo", "sac"), default="trpo", help="sac: 1 environment only")
    parser.add_argument(
        "--disc-every", type=int, nargs="+", default=[1],
        help="sac: environment steps between discriminator steps, one row each (1: DAC's schedule)",
    )  # fmt: skip
    parser.add_argument(
        "--rewards", choices=("batch", "step"), nargs="+", default=["batch"],
        help="trpo: a rollout's rewards in one batch at its end (the default) or step by step, one row each",
    )  # fmt: skip
    args = parser.parse_args()
    env_id = resolve_env_id(args.env)
    env = gym.make(env_id)
    if args.demos:
        demos = load_demos(args.demos)
        demos = demos.take(min(4, demos.n_trajectories))
    else:
        episodes = collect_demos(env, lambda obs: env.action_space.sample(), 400, seed=args.seed)
        n = min(4000, len(episodes)) // 4 * 4
        demos = Demonstrations.from_arrays(episodes.obs[:n], episodes.acts[:n], [n // 4] * 4)
    demos = demos.subsample(every=20, seed=args.seed)
    th.set_num_threads(1)  # both runs alike; small networks gain nothing from more threads
    print(f"{env_id}: {args.algo.upper()}, {args.steps} steps per run, {len(demos)} expert pairs, torch threads=1")
    if args.algo == "sac":
        print("SAIL-b: absorbing states, gradient penalty 10 (the runner's off-policy reward)")
    print(
        f"{'n_envs':>6} {'disc every':>10} {'rewards':>7} {'env reward steps/s':>19} {'SAIL-b steps/s':>15} "
        f"{'learn ratio':>12} {'CPU ratio':>10} {'RED fit (s, once)':>18} {'ratio incl. fit':>16}"
    )
    if args.algo == "sac":
        rows = [(1, k, "sampled") for k in args.disc_every]
    else:
        rows = [(n, 1, mode) for n in (1, 8) for mode in args.rewards]
    for n_envs, disc_every, mode in rows:
        base = sail = setup = base_cpu = sail_cpu = float("inf")
        for _ in range(args.repeats):  # alternate, so drifts of the machine hit both alike
            _, learn, cpu = timed_run(env_id, n_envs, args.steps, demos, False, args.seed, args.algo)
            base, base_cpu = min(base, learn), min(base_cpu, cpu)
            fit, learn, cpu = timed_run(
                env_id, n_envs, args.steps, demos, True, args.seed, args.algo, disc_every, mode == "batch"
            )
            sail, setup, sail_cpu = min(sail, learn), min(setup, fit), min(sail_cpu, cpu)
        every = str(disc_every) if args.algo == "sac" else "-"
        print(
            f"{n_envs:>6} {every:>10} {mode:>7} {args.steps / base:>19.0f} {args.steps / sail:>15.0f} {sail / base:>11.3f}x"
            f" {sail_cpu / base_cpu:>9.3f}x {setup:>18.2f} {(sail + setup) / base:>15.3f}x"
        )


if __name__ == "__main__":
    main()
