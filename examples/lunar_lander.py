"""
Imitate gymnasium's LunarLander heuristic controller with SAIL-b and TRPO.

1. Record 10 demonstration episodes of the built-in heuristic (the paper used 10 human landings).
2. Train sb3-contrib's TRPO, unchanged, on the learned SAIL-b reward (the environment's reward
   is never shown to the agent). The wrapper's callback applies sb3-sail's recipe for LunarLander
   (``sb3_sail.Recipe``, beyond the paper): the policy starts from a clone of the demonstrations
   and is pulled back to it after each update.
3. Evaluate the policy for 50 deterministic episodes on the environment's own reward, next to
   the expert's return.

    python examples/lunar_lander.py                # under 10 minutes on a 2-core CPU
    python examples/lunar_lander.py --steps 1000000 --save runs/lunar

Needs the box2d extra: ``pip install "sb3-sail[box2d]"``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th
from sb3_contrib import TRPO
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

from sb3_sail import METHODS, VecSAILWrapper, load_demos, lunar_lander_id
from sb3_sail.demos.rollouts import collect_demos, lunar_lander_heuristic
from sb3_sail.experiments.hyperparams import paper_trpo_kwargs


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=300_000, help="environment steps of TRPO (default: %(default)s)")
    parser.add_argument("--method", default="sail-b", choices=METHODS)
    parser.add_argument("--n-envs", type=int, default=8)
    parser.add_argument("--dummy", action="store_true", help="step the environments in this process (default: SubprocVecEnv)")
    parser.add_argument("--episodes", type=int, default=10, help="expert demonstration episodes")
    parser.add_argument("--demos", type=Path, default=None, help="use this .npz instead of recording the heuristic")
    parser.add_argument("--eval-episodes", type=int, default=50)
    parser.add_argument("--clone-steps", type=int, default=None, help="cloning steps first (0: none; default: the recipe's)")
    parser.add_argument(
        "--pull-steps", type=int, default=None, help="cloning steps after each TRPO update (0: none; default: the recipe's)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--save", type=Path, default=None, help="folder for the policy, reward model and demos")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    return parser.parse_args()


def main() -> None:
    args = parse_args()
    start_all = time.time()
    env_id = lunar_lander_id()
    th.set_num_threads(1)  # small networks: threads cost more than they give

    if args.demos is not None:
        demos = load_demos(args.demos)
    else:
        expert_env = gym.make(env_id)
        demos = collect_demos(expert_env, lunar_lander_heuristic(expert_env), args.episodes, seed=args.seed + 10_000)
    expert_mean, expert_std = float(np.mean(demos.returns)), float(np.std(demos.returns))
    print(f"{env_id}: {demos.n_trajectories} expert episodes, {len(demos)} pairs, return {expert_mean:.1f} ± {expert_std:.1f}")

    # Box2D stepping dominates here: worker processes use every core. The reward is still
    # computed in this process, for all environments at once (VecSAILWrapper).
    vec_env_cls = DummyVecEnv if args.dummy else SubprocVecEnv
    venv = make_vec_env(env_id, n_envs=args.n_envs, seed=args.seed, vec_env_cls=vec_env_cls)
    venv = VecSAILWrapper(venv, demos, method=args.method, seed=args.seed)
    if venv.reward_model.sigma is not None:
        print(f"support estimator fitted, sigma = {venv.reward_model.sigma:.4g}")
    # The paper's TRPO (OpenAI baselines' defaults): 1024 steps per batch, max KL 0.01, ...
    model = TRPO("MlpPolicy", venv, seed=args.seed, verbose=0, **paper_trpo_kwargs(args.n_envs))
    start = time.time()
    # every 3 rollouts, the discriminator trains on each of them (one Adam step per rollout)
    callback = venv.callback(train_freq=3, clone_steps=args.clone_steps, pull_steps=args.pull_steps)
    model.learn(args.steps, callback=callback, progress_bar=not args.no_progress)
    elapsed = time.time() - start
    print(f"trained {args.steps} steps in {elapsed:.0f} s ({args.steps / elapsed:.0f} steps/s)")
    venv.close()

    eval_env = Monitor(gym.make(env_id))  # the environment's own reward and termination
    eval_env.reset(seed=args.seed + 1)
    returns, _ = evaluate_policy(
        model, eval_env, n_eval_episodes=args.eval_episodes, deterministic=True, return_episode_rewards=True
    )
    print(f"\n{'':>8} {'return over ' + str(args.eval_episodes) + ' episodes':>28}")
    print(f"{args.method:>8} {np.mean(returns):>20.1f} ± {np.std(returns):.1f}")
    print(f"{'expert':>8} {expert_mean:>20.1f} ± {expert_std:.1f}   ({demos.n_trajectories} demonstrations)")
    print(f"landed (return >= 200): {np.mean(np.asarray(returns) >= 200):.0%} of episodes")

    print(f"total time {time.time() - start_all:.0f} s")
    if args.save is not None:
        args.save.mkdir(parents=True, exist_ok=True)
        model.save(args.save / "policy.zip")
        venv.reward_model.save(args.save / "reward.pt")
        demos.save(args.save / "demos.npz")
        np.save(args.save / "eval_returns.npy", np.asarray(returns))
        print(f"saved to {args.save}")


if __name__ == "__main__":
    main()
